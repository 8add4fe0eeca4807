// Small helpers of the HTML reports: escaping, number formatting, gnuplot plots as inline SVG.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aggfit::cli::html {

std::string escape(const std::string& s);
std::string g(double v);  // "%.4g", "–" for non-finite
bool have_gnuplot();
// Runs a gnuplot script in `work`; returns the SVG element (empty on failure).
std::string plot(const std::filesystem::path& work, const std::string& name,
                 const std::string& script);
// A gnuplot inline data block $name from columns (NaN for missing).
std::string block(const std::string& name, const std::vector<std::vector<double>>& columns);

}  // namespace aggfit::cli::html
