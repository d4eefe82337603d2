target_sources(wheelset_lib PRIVATE
  profile.cpp
  parametric.cpp
)
