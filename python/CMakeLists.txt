# The Python module `drumca` (python/README.md): python/drumcamodule.c over
# the static libdrumca, built as drumca.<SOABI>.so in this build directory
# (e.g. build/python/drumca.cpython-311-x86_64-linux-gnu.so).
Python3_add_library(drumca_python MODULE WITH_SOABI drumcamodule.c)
set_target_properties(drumca_python PROPERTIES OUTPUT_NAME drumca
  C_VISIBILITY_PRESET hidden)
target_link_libraries(drumca_python PRIVATE drumca Python3::NumPy)
# The loaders open files as the library's readers do (io/text_file.h's
# drumca_open_regular), an internal header of the static library.
target_include_directories(drumca_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
# The project's warnings, all of them: Python's and numpy's headers are
# system headers (-isystem), so their own code does not warn.
target_compile_options(drumca_python PRIVATE ${DRUMCA_WARNINGS})

# Where `cmake --install` puts the module, relative to the prefix:
# Debian's python3 reads <prefix>/lib/python3/dist-packages for prefix /usr
# (other prefixes: add the directory to PYTHONPATH).
set(DRUMCA_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Install directory of the Python module, relative to the prefix")
install(TARGETS drumca_python
        LIBRARY DESTINATION ${DRUMCA_PYTHON_INSTALL_DIR})

if(DRUMCA_TESTS)
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_drumca.py
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(python PROPERTIES ENVIRONMENT
    "PYTHONPATH=$<TARGET_FILE_DIR:drumca_python>;DRUMCA_BIN=$<TARGET_FILE:drumca_cli>;DRUMCA_PY_WORK=${CMAKE_CURRENT_BINARY_DIR}/python_work;PYTHONDONTWRITEBYTECODE=1")
endif()

# The example examples/python/rho_yt.py (a short run of it, then a check
# that it wrote a PNG), only when matplotlib imports.
if(DRUMCA_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import matplotlib"
                  RESULT_VARIABLE DRUMCA_MATPLOTLIB_RC OUTPUT_QUIET ERROR_QUIET)
  if(DRUMCA_MATPLOTLIB_RC EQUAL 0)
    add_test(NAME python_example
             COMMAND ${Python3_EXECUTABLE} -c [=[
import os, subprocess, sys
out, script = sys.argv[1], sys.argv[2]
if os.path.exists(out):
    os.remove(out)
subprocess.run([sys.executable, script, "--steps", "60", "--every", "10",
                "--ny", "40", "--out", out], check=True)
with open(out, "rb") as f:
    head = f.read(16)
assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR", head
size = os.path.getsize(out)
assert size > 0
print("ok: %s is a PNG of %d bytes" % (out, size))
]=] ${CMAKE_BINARY_DIR}/rho_yt.png
                     ${PROJECT_SOURCE_DIR}/examples/python/rho_yt.py)
    set_tests_properties(python_example PROPERTIES ENVIRONMENT
      "PYTHONPATH=$<TARGET_FILE_DIR:drumca_python>;MPLCONFIGDIR=${CMAKE_CURRENT_BINARY_DIR}/mplconfig;PYTHONDONTWRITEBYTECODE=1")
  else()
    message(STATUS "drumca: test python_example OFF (matplotlib does not import)")
  endif()
endif()
