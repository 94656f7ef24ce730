include(Catch)
foreach(folder core road_profiles driveline drivers plant can estimators scenarios montecarlo apps)
  add_subdirectory(${folder})
endforeach()
