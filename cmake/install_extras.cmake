# The man page vds(1) and the documentation, installed with the program (included at the end of
# the top-level CMakeLists.txt):
#   <prefix>/share/man/man1/vds.1
#   <prefix>/share/doc/vds/{README.md,LICENSE}, docs/*.md and examples/ (the library example and
#   the Slurm array job with its merge step), laid out as in the source tree so the documents'
#   references to one another (docs/model.md, examples/slurm/README.md, ...) hold there too.
if(NOT VDS_CORE_ONLY)
  install(FILES man/vds.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()
install(FILES README.md LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md")
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples USE_SOURCE_PERMISSIONS)
