# The Debian package of make package, built with CPack from this build tree, extracted into a
# temporary root and run from there: its Depends, the report of paper-nominal drawn by the
# module found through the RUNPATH, the man page and the bash completion (debian_package_test.sh).
# CPack installs the build tree into the test's temporary folder; of the build tree it rewrites
# only install_manifest.txt, as cmake --install does.
# Skipped when dpkg-deb is missing (not Debian).
add_test(NAME debian_package
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/debian_package_test.sh ${CMAKE_CPACK_COMMAND} ${CMAKE_BINARY_DIR})
set_tests_properties(debian_package PROPERTIES
                     TIMEOUT 300
                     SKIP_RETURN_CODE 77
                     LABELS package)
