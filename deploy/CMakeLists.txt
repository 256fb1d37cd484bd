# What an installation of aftc ships besides the executables (GNUInstallDirs):
#   <datadir>/aftc/      the data directory of the executables (components/common/data_dir.hpp),
#                        laid out like deploy/: qos/ config/ scenarios/ systemd/ security/, and
#                        tools/ (the figure scripts of docs/), dashboard/ (the page of
#                        aftc-supervisor dashboard; its chart library is Debian's libjs-dygraphs)
#   <docdir>/            README.md and docs/*.md
# Scenarios name their vehicle (and any road CSV) relative to themselves: scenarios/ and config/
# keep their relative places, and every file of deploy/scenarios/ is installed.
set(AFTC_INSTALL_DATA "${CMAKE_INSTALL_DATADIR}/aftc")
set(aftc_exec_perms OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

install(DIRECTORY qos/ DESTINATION ${AFTC_INSTALL_DATA}/qos
  PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE PATTERN "*.py" PERMISSIONS ${aftc_exec_perms})
install(DIRECTORY config/ DESTINATION ${AFTC_INSTALL_DATA}/config)
install(DIRECTORY scenarios/ DESTINATION ${AFTC_INSTALL_DATA}/scenarios)
install(DIRECTORY systemd/ DESTINATION ${AFTC_INSTALL_DATA}/systemd PATTERN "*.sh" PERMISSIONS ${aftc_exec_perms})
install(DIRECTORY dashboard/ DESTINATION ${AFTC_INSTALL_DATA}/dashboard)
install(DIRECTORY security/ DESTINATION ${AFTC_INSTALL_DATA}/security PATTERN "*.sh" PERMISSIONS ${aftc_exec_perms})
install(FILES ${PROJECT_SOURCE_DIR}/docs/plot_study.py ${PROJECT_SOURCE_DIR}/docs/plot_compare.py
  DESTINATION ${AFTC_INSTALL_DATA}/tools PERMISSIONS ${aftc_exec_perms})

install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR} FILES_MATCHING PATTERN "*.md")
