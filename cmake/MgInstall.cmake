# `cmake --install`: the morphogrid binary (component morphogrid), and the
# systemd units with their sysusers.d file and example configuration
# (component systemd). The binary needs no data files at run time: the
# dashboard's and replay viewer's assets are built into it (web/); the
# figures' text needs the DejaVu fonts (Debian fonts-dejavu-core), a
# system package.
#
#   cmake --install build/release                       # everything, under /usr/local
#   cmake --install build/release --component morphogrid  # the binary alone (containers)
include(GNUInstallDirs)

install(TARGETS morphogrid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT morphogrid)

option(MG_INSTALL_SYSTEMD "Install the systemd units (deploy/systemd/)" ON)
if(MG_INSTALL_SYSTEMD)
  # The units name /usr/local/bin/morphogrid, where the default prefix puts
  # it; installed under another prefix, they name that prefix's binary.
  set(MG_UNIT_BINARY "${CMAKE_INSTALL_FULL_BINDIR}/morphogrid")
  foreach(unit morphogrid-coordinator.service morphogrid-worker@.service)
    set(src ${PROJECT_SOURCE_DIR}/deploy/systemd/${unit})
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${src})
    file(READ ${src} text)
    string(REPLACE "/usr/local/bin/morphogrid " "${MG_UNIT_BINARY} " text "${text}")
    set(out ${PROJECT_BINARY_DIR}/systemd/${unit})
    set(old "")
    if(EXISTS ${out})
      file(READ ${out} old)
    endif()
    if(NOT old STREQUAL text)  # rewritten only when it changes
      file(WRITE ${out} "${text}")
    endif()
    # systemd reads units from /usr/local/lib/systemd/system and /usr/lib/systemd/system.
    install(FILES ${out} DESTINATION lib/systemd/system COMPONENT systemd)
  endforeach()
  install(FILES deploy/systemd/morphogrid.sysusers.conf DESTINATION lib/sysusers.d
          RENAME morphogrid.conf COMPONENT systemd)
  install(FILES deploy/systemd/dds.env deploy/systemd/coordinator.env deploy/systemd/worker.env
                deploy/dds/loopback.xml
          DESTINATION ${CMAKE_INSTALL_DATADIR}/morphogrid/examples COMPONENT systemd)
endif()
