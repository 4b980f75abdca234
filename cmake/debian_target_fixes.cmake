# Debian 12's packaged CMake configs carry include paths that do not exist on a minimal
# machine (OpenColorIO's config sits in
# /usr/share/cmake and derives the prefix "/" from it). CMake refuses imported targets
# with missing include paths, so keep only the ones that exist.
function(ct_drop_missing_include_dirs target)
  get_target_property(dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  if(NOT dirs)
    return()
  endif()
  set(kept "")
  foreach(d IN LISTS dirs)
    if(EXISTS "${d}")
      list(APPEND kept "${d}")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${kept}")
endfunction()

ct_drop_missing_include_dirs(OpenColorIO::OpenColorIO)
