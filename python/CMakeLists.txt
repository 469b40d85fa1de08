# The Python package `hhv` (docs/python.md): the pybind11 module _hhv, one binding file per area,
# and the package's .py files, laid out under build/python/hhv so that PYTHONPATH=build/python
# imports it.
file(GLOB binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
pybind11_add_module(_hhv MODULE NO_EXTRAS ${binding_sources})
target_link_libraries(_hhv PRIVATE hhv_experiments)
# The static libraries' symbols stay inside the module.
target_link_options(_hhv PRIVATE -Wl,--exclude-libs,ALL)
set(hhv_python_dir ${PROJECT_BINARY_DIR}/python/hhv)
set_target_properties(_hhv PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${hhv_python_dir})
file(GLOB package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hhv/*.py)
foreach(f ${package_files})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${hhv_python_dir}/${name} COPYONLY)
endforeach()
