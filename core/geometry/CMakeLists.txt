# One cone or ray against one primitive: the quick in/out test and the hit (cone_hit),
# ray intersection, and whether a surface faces the cone (surface_visibility).
add_library(ct_geometry STATIC cone_hit.cpp ray_intersect.cpp surface_visibility.cpp)
target_link_libraries(ct_geometry PUBLIC ct_base ct_coverage)
