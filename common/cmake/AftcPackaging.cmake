# The Debian package of aftc: `cpack -G DEB` in the build directory writes
# aftc_<version>_<arch>.deb with what `cmake --install` installs, below /usr. The runtime
# dependencies come from the linked shared libraries (dpkg-shlibdeps, package dpkg-dev); the
# shipped scripts' tools are recommended or suggested.
set(CPACK_PACKAGE_NAME aftc)
set(CPACK_PACKAGE_VENDOR aftc)
set(CPACK_PACKAGE_CONTACT "aftc maintainers <aftc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "active fault-tolerant suspension control over DDS")
set(CPACK_PACKAGE_DESCRIPTION
  "Half-car plant, fault observer, fault-tolerant controller and supervisor as Fast DDS processes,\n\
the offline design (aftc-design) and single-process simulation (aftc-sim), with QoS profiles,\n\
scenarios, systemd unit templates (/usr/share/aftc/systemd/install.sh) and DDS Security tooling.")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # aftc_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# The dashboard's page loads Debian's chart library from /usr/share/javascript/dygraphs (no
# shared library: shlibdeps cannot find it).
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libjs-dygraphs")
# make_profile.py, make_security.sh, the discovery server unit, the figure scripts; Octave
# loads the MAT recordings
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3, openssl")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "fastdds-tools, python3-matplotlib, octave, systemd")
include(CPack)
