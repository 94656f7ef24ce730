include(Catch)
foreach(folder plant can scenarios montecarlo apps)
  add_subdirectory(${folder})
endforeach()
