# Man pages, bash completion, pkg-config file, the licence, and the Debian packages (issue 30).
# Included from the top-level CMakeLists.txt after the install rules of the libraries and tools.

# --- Man pages, generated at build time from the tools' own --help by help2man (Debian package
# help2man), with the EXAMPLES, EXIT STATUS and SEE ALSO sections of man/*.h2m.
find_program(FIVEBAR_HELP2MAN help2man)
find_program(FIVEBAR_GZIP gzip)
set(fivebar_man_dir ${PROJECT_BINARY_DIR}/man)
if(FIVEBAR_HELP2MAN AND FIVEBAR_GZIP)
  set(fivebar_man_pages)
  foreach(tool fivebar-plan fivebar-sim)
    if(tool STREQUAL fivebar-plan)
      set(what "plan five-bar robot trajectories that cross Type 2 singularities")
    else()
      set(what "replay a five-bar trajectory in closed loop and judge the Type 2 crossing")
    endif()
    # Run by name from its directory, so that the usage line says "fivebar-plan", not a build path.
    add_custom_command(OUTPUT ${fivebar_man_dir}/${tool}.1 ${fivebar_man_dir}/${tool}.1.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${fivebar_man_dir}
      COMMAND ${CMAKE_COMMAND} -E env "PATH=$<TARGET_FILE_DIR:${tool}>:$ENV{PATH}"
              ${FIVEBAR_HELP2MAN} --no-info --version-string=${PROJECT_VERSION} --name=${what}
              --include=${PROJECT_SOURCE_DIR}/man/${tool}.h2m --output=${fivebar_man_dir}/${tool}.1 ${tool}
      COMMAND ${FIVEBAR_GZIP} -9nc ${fivebar_man_dir}/${tool}.1 > ${fivebar_man_dir}/${tool}.1.gz
      DEPENDS ${tool} ${PROJECT_SOURCE_DIR}/man/${tool}.h2m
      COMMENT "help2man: ${tool}.1" VERBATIM)
    list(APPEND fivebar_man_pages ${fivebar_man_dir}/${tool}.1.gz)
  endforeach()
  add_custom_target(fivebar_man ALL DEPENDS ${fivebar_man_pages})
  install(FILES ${fivebar_man_pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tools)
else()
  message(STATUS "fivebar: man pages not built (they need help2man and gzip: scripts/setup.sh installs them)")
endif()

# --- Bash completion: one file for both tools, under each tool's name (bash-completion loads
# completions/<command> on first use).
foreach(tool fivebar-plan fivebar-sim)
  install(FILES completions/fivebar.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
          RENAME ${tool} COMPONENT tools)
endforeach()

# --- pkg-config: the static libraries with their link dependencies (a consumer of the static
# libraries always needs them). The prefix is found from the file's own place (${pcfiledir}), so the
# same file serves `cmake --install --prefix X`, a relocated copy and the Debian package.
set(FIVEBAR_PC_EXTRA_LIBS "")
if(FIVEBAR_WITH_MUJOCO)
  set(FIVEBAR_PC_EXTRA_LIBS "-lmujoco")
endif()
file(RELATIVE_PATH fivebar_pc_up /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
set(FIVEBAR_PC_PREFIX "\${pcfiledir}/${fivebar_pc_up}")
string(REGEX REPLACE "/$" "" FIVEBAR_PC_PREFIX "${FIVEBAR_PC_PREFIX}")
configure_file(packaging/fivebar.pc.in ${PROJECT_BINARY_DIR}/packaging/fivebar.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/packaging/fivebar.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)

# --- Licence and copyright: LICENSE and THIRD-PARTY.md in the documentation directory; the Debian
# copyright file of each package.
install(FILES LICENSE THIRD-PARTY.md README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/fivebar COMPONENT tools)
file(READ LICENSE fivebar_license)
string(REGEX REPLACE "\n\n" "\n.\n" fivebar_license "${fivebar_license}")
string(REGEX REPLACE "\n([^\n])" "\n \\1" FIVEBAR_LICENSE_TEXT " ${fivebar_license}")
string(REGEX REPLACE "\n$" "" FIVEBAR_LICENSE_TEXT "${FIVEBAR_LICENSE_TEXT}")
configure_file(packaging/copyright.in ${PROJECT_BINARY_DIR}/packaging/copyright @ONLY)

# --- Debian packages: cpack -G DEB in the build directory gives fivebar (tools, data, plot
# scripts, solver module, man pages, completion) and libfivebar-dev (headers, static libraries,
# CMake package, pkg-config file). Dependencies by dpkg-shlibdeps.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME fivebar)
set(CPACK_PACKAGE_VENDOR "the fivebar-plan authors")
# No mailing address exists yet: the .invalid domain says so (and satisfies lintian).
set(CPACK_PACKAGE_CONTACT "the fivebar-plan authors <fivebar-plan@fivebar-plan.invalid>")
set(CPACK_STRIP_FILES ON)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX ${FIVEBAR_PACKAGE_PREFIX})
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL tools dev)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_TOOLS_PACKAGE_NAME fivebar)
set(CPACK_DEBIAN_TOOLS_PACKAGE_SECTION science)
set(CPACK_DEBIAN_TOOLS_DESCRIPTION "planner and simulator for five-bar robots crossing Type 2 singularities
fivebar-plan plans trajectories that take a five-bar parallel robot through its
Type 2 (parallel) singularities, optimises them (Ipopt, NLopt) and analyses the
workspace; fivebar-sim replays them in closed loop with multi-model computed
torque control. With the bundled robot data, plot scripts, the solver module,
man pages and bash completion.")
# The plot scripts run /usr/bin/python3 with these (not found by dpkg-shlibdeps).
set(CPACK_DEBIAN_TOOLS_PACKAGE_DEPENDS "python3, python3-matplotlib, python3-numpy, python3-yaml")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libfivebar-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_DESCRIPTION "five-bar Type 2 crossing planner and simulator - development files
The fivebar libraries (static, one per layer: model, trajectory, planner,
control, sim, optimize, io, report, pipeline), their headers, the CMake package
(find_package(fivebar)) and the pkg-config file (fivebar.pc). The optimiser
loads the solver module of the fivebar package.")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "fivebar (= ${PROJECT_VERSION}), libeigen3-dev, libyaml-cpp-dev")
if(FIVEBAR_WITH_MUJOCO)
  string(APPEND CPACK_DEBIAN_DEV_PACKAGE_DEPENDS ", libmujoco-dev")
endif()
# Each package's copyright file and changelog (a native package's changelog.gz), where Debian
# policy wants them.
string(TIMESTAMP fivebar_changelog_date "%a, %d %b %Y %H:%M:%S +0000" UTC)
foreach(pkg fivebar libfivebar-dev)
  if(pkg STREQUAL fivebar)
    set(component tools)
  else()
    set(component dev)
  endif()
  file(WRITE ${PROJECT_BINARY_DIR}/packaging/${pkg}/changelog
"${pkg} (${PROJECT_VERSION}) unstable; urgency=medium

  * Release ${PROJECT_VERSION}.

 -- ${CPACK_PACKAGE_CONTACT}  ${fivebar_changelog_date}
")
  execute_process(COMMAND gzip -9nkf ${PROJECT_BINARY_DIR}/packaging/${pkg}/changelog)
  install(FILES ${PROJECT_BINARY_DIR}/packaging/copyright ${PROJECT_BINARY_DIR}/packaging/${pkg}/changelog.gz
          DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/${pkg} COMPONENT ${component})
endforeach()
include(CPack)
