# Writes generated/version.cpp: the project version and, in a git checkout, the commit it was
# built from ("0.1.0 (git 0123456789ab)", "+dirty" when tracked files differ from it). Run at
# configure time and again by the aggfit_version target at every build, so `aggfit --version`
# and every output's provenance name the commit that was built, not the one last configured;
# configure_file rewrites the file only when the text changes, so an unchanged commit
# recompiles nothing.
#
# Inputs: AGGFIT_SOURCE_DIR, AGGFIT_BINARY_DIR, AGGFIT_PROJECT_VERSION, AGGFIT_GIT (may be empty).
set(AGGFIT_VERSION_TEXT "${AGGFIT_PROJECT_VERSION}")
if(AGGFIT_GIT AND EXISTS "${AGGFIT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${AGGFIT_GIT}" rev-parse --short=12 HEAD
                  WORKING_DIRECTORY "${AGGFIT_SOURCE_DIR}" OUTPUT_VARIABLE aggfit_commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE aggfit_git_result)
  if(aggfit_git_result EQUAL 0 AND aggfit_commit)
    execute_process(COMMAND "${AGGFIT_GIT}" diff --quiet HEAD --
                    WORKING_DIRECTORY "${AGGFIT_SOURCE_DIR}" RESULT_VARIABLE aggfit_dirty
                    OUTPUT_QUIET ERROR_QUIET)
    set(aggfit_suffix "")
    if(aggfit_dirty EQUAL 1)
      set(aggfit_suffix "+dirty")
    endif()
    set(AGGFIT_VERSION_TEXT "${AGGFIT_PROJECT_VERSION} (git ${aggfit_commit}${aggfit_suffix})")
  endif()
endif()
configure_file("${AGGFIT_SOURCE_DIR}/cmake/version.cpp.in"
               "${AGGFIT_BINARY_DIR}/generated/version.cpp" @ONLY)
