# Find a Python 3 interpreter that has matplotlib, numpy, h5py and pandas. The first python3 on PATH may be a
# build without Debian's modules, so every candidate is asked to import them, and the first that can wins.
# Override with -DTOUGHNESS_PYTHON=/path/to/python3.
set(_candidates)
if(TOUGHNESS_PYTHON)
  list(APPEND _candidates ${TOUGHNESS_PYTHON})
endif()
if(Python3_EXECUTABLE)
  list(APPEND _candidates ${Python3_EXECUTABLE})
endif()
find_program(_path_python3 NAMES python3 NO_CACHE)
list(APPEND _candidates /usr/bin/python3 ${_path_python3} /usr/local/bin/python3)
list(REMOVE_DUPLICATES _candidates)

set(_found "")
foreach(py IN LISTS _candidates)
  if(EXISTS "${py}")
    execute_process(COMMAND "${py}" -c "import matplotlib, numpy, h5py, pandas, pytest"
                    RESULT_VARIABLE _rc OUTPUT_QUIET ERROR_QUIET)
    if(_rc EQUAL 0)
      set(_found "${py}")
      break()
    endif()
  endif()
endforeach()

if(_found STREQUAL "")
  message(FATAL_ERROR "No Python 3 with matplotlib, numpy, h5py, pandas and pytest among: ${_candidates}. "
                      "Run scripts/setup.sh (installs python3-matplotlib python3-numpy python3-h5py python3-pandas python3-pytest).")
endif()
set(TOUGHNESS_PYTHON "${_found}" CACHE FILEPATH "Python interpreter used by reports and Python tests" FORCE)
message(STATUS "toughness: Python for reports and tests: ${TOUGHNESS_PYTHON}")
