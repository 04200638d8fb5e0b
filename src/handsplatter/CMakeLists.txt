# Layers, bottom up (docs/ARCHITECTURE.md): a module may link only the ones listed before it.
foreach(module core io stats goniometry nn hands splat synth video study segment sfm reconstruct handfit report pipeline train)
  if(HS_ONLY_MODULES AND NOT module IN_LIST HS_ONLY_MODULES)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
