// aggfit's version as every output file records it: "0.1.0", with the git commit when built
// from a checkout ("0.1.0 (git 1a2b3c4d5e6f)", the commit at the last CMake configure).
#pragma once

namespace aggfit {

const char* version();

}  // namespace aggfit
