# aggfit::calibrate — measured data (import, cleaning, normalization) and, from step 5, the
# calibration layer. Sees the engine through config in, result out.
add_library(aggfit_calibrate STATIC
  experiment/text_file.cpp
  experiment/readers.cpp
  experiment/clean.cpp
  experiment/dataset.cpp
  experiment/import.cpp
)
add_library(aggfit::calibrate ALIAS aggfit_calibrate)
target_include_directories(aggfit_calibrate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aggfit_calibrate PUBLIC aggfit::engine PRIVATE aggfit_warnings)
