include(Catch)
foreach(folder plant can estimators scenarios montecarlo apps)
  add_subdirectory(${folder})
endforeach()
