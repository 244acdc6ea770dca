# Install rules (included from the top-level CMakeLists.txt):
#   lib/       libdrumca.so.X.Y.Z, libdrumca.so.0 (SONAME), libdrumca.so,
#              libdrumca.a, and in an MPI build libdrumca_mpi likewise
#   include/drumca/  the public headers and the generated version.h
#   lib/pkgconfig/drumca.pc (and drumca_mpi.pc), lib/cmake/drumca/
#              (find_package(drumca))
#   bin/drumca, share/man/man1/drumca.1,
#   share/doc/drumca/ (README.md, LICENSE, docs/*.md: the reference pages),
#   share/drumca/sweeps/ (the example sweep specs of scripts/sweeps/),
#   share/bash-completion/completions/drumca, share/zsh/site-functions/_drumca
# drumca_plot (PLplot figures) and drumca_analysis (the claim criteria) are
# the program's own static libraries; their headers live beside their code
# in src/ and are not installed. Paths follow GNUInstallDirs.
include(CMakePackageConfigHelpers)

set(DRUMCA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/drumca)

set(DRUMCA_INSTALLED_LIBS drumca_shared drumca)
if(DRUMCA_HAVE_MPI)
  list(APPEND DRUMCA_INSTALLED_LIBS drumca_mpi_shared drumca_mpi)
endif()
install(TARGETS ${DRUMCA_INSTALLED_LIBS} EXPORT drumcaTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS drumca_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The public headers: exactly include/drumca/*.h (the internal headers,
# MPI's included, live in src/: a program runs over MPI through run.h once
# it called drumca_mpi_use, drumca/mpi.h).
file(GLOB DRUMCA_PUBLIC_HEADERS CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/include/drumca/*.h)
install(FILES ${DRUMCA_PUBLIC_HEADERS}
              ${CMAKE_CURRENT_BINARY_DIR}/include/drumca/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/drumca)

# drumca.pc, relocatable: its prefix is found from the file's own place
# (${pcfiledir}), so `cmake --install --prefix P` needs no reconfigure.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}" OR
   IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(DRUMCA_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(DRUMCA_PC_LIBDIR "${CMAKE_INSTALL_FULL_LIBDIR}")
  set(DRUMCA_PC_INCLUDEDIR "${CMAKE_INSTALL_FULL_INCLUDEDIR}")
else()
  file(RELATIVE_PATH _drumca_up "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" _drumca_up "${_drumca_up}")
  set(DRUMCA_PC_PREFIX "\${pcfiledir}/${_drumca_up}")
  set(DRUMCA_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
  set(DRUMCA_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
# libdrumca links no MPI; drumca_mpi.pc (libdrumca_mpi) requires drumca
# and the MPI's own module, or names MPI's flags where it has none.
if(DRUMCA_HAVE_MPI)
  set(DRUMCA_PC_REQUIRES "drumca")
  set(DRUMCA_PC_CFLAGS "")
  set(DRUMCA_PC_LIBS "")
  pkg_search_module(DRUMCA_MPI_PC QUIET ompi-c mpich mpi-c)
  if(DRUMCA_MPI_PC_FOUND)
    string(APPEND DRUMCA_PC_REQUIRES " ${DRUMCA_MPI_PC_MODULE_NAME}")
  else()
    foreach(dir IN LISTS MPI_C_INCLUDE_DIRS)
      string(APPEND DRUMCA_PC_CFLAGS " -I${dir}")
    endforeach()
    foreach(lib IN LISTS MPI_C_LIBRARIES)
      string(APPEND DRUMCA_PC_LIBS " ${lib}")
    endforeach()
  endif()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/drumca_mpi.pc.in
                 ${CMAKE_CURRENT_BINARY_DIR}/drumca_mpi.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/drumca_mpi.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/drumca.pc.in
               ${CMAKE_CURRENT_BINARY_DIR}/drumca.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/drumca.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The CMake package: drumca::drumca (shared) and drumca::drumca_static,
# and in an MPI build drumca::drumca_mpi and drumca::drumca_mpi_static.
install(EXPORT drumcaTargets NAMESPACE drumca:: DESTINATION ${DRUMCA_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/drumcaConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/drumcaConfig.cmake
  INSTALL_DESTINATION ${DRUMCA_CMAKE_DIR})
# The SONAME stays libdrumca.so.0 through the 0.x series, so any 0.x asks
# for the same major version.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/drumcaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/drumcaConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/drumcaConfigVersion.cmake
        DESTINATION ${DRUMCA_CMAKE_DIR})

install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/docs/drumca.1
        DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/README.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE)
  install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/LICENSE
          DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
# The reference pages in a docs/ folder beside README.md, as in the source,
# so that README.md's links (docs/model.md) and theirs to each other hold.
# The top-level pages only: reproduction/ is a report with its figures.
file(GLOB DRUMCA_DOC_PAGES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/docs/*.md)
install(FILES ${DRUMCA_DOC_PAGES} DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
# The example sweep specs (drumca sweep PREFIX/share/drumca/sweeps/X.ini).
file(GLOB DRUMCA_SWEEP_SPECS CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/scripts/sweeps/*.ini)
install(FILES ${DRUMCA_SWEEP_SPECS}
        DESTINATION ${CMAKE_INSTALL_DATADIR}/drumca/sweeps)

# The shell completion scripts, written by the program itself from its
# settings table at build time (drumca completion bash|zsh), where
# bash-completion and zsh look for them.
set(DRUMCA_COMPLETION_DIR ${CMAKE_CURRENT_BINARY_DIR}/completion)
add_custom_command(
  OUTPUT ${DRUMCA_COMPLETION_DIR}/drumca ${DRUMCA_COMPLETION_DIR}/_drumca
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DRUMCA_COMPLETION_DIR}
  COMMAND ${CMAKE_COMMAND} -DDRUMCA=$<TARGET_FILE:drumca_cli> -DSHELL=bash
          -DOUT=${DRUMCA_COMPLETION_DIR}/drumca
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/completion.cmake
  COMMAND ${CMAKE_COMMAND} -DDRUMCA=$<TARGET_FILE:drumca_cli> -DSHELL=zsh
          -DOUT=${DRUMCA_COMPLETION_DIR}/_drumca
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/completion.cmake
  DEPENDS drumca_cli ${CMAKE_CURRENT_SOURCE_DIR}/cmake/completion.cmake
  VERBATIM)
add_custom_target(drumca_completion ALL
  DEPENDS ${DRUMCA_COMPLETION_DIR}/drumca ${DRUMCA_COMPLETION_DIR}/_drumca)
install(FILES ${DRUMCA_COMPLETION_DIR}/drumca
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
install(FILES ${DRUMCA_COMPLETION_DIR}/_drumca
        DESTINATION ${CMAKE_INSTALL_DATADIR}/zsh/site-functions)
