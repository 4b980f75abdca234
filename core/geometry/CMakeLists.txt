# One cone or ray against one primitive: the quick in/out test and the hit (cone_hit),
# ray intersection, whether a surface faces the cone (surface_visibility), and what a
# mirror or a lens does to a cone (cone_optics).
add_library(ct_geometry STATIC cone_hit.cpp cone_optics.cpp ray_intersect.cpp surface_visibility.cpp)
target_link_libraries(ct_geometry PUBLIC ct_base ct_coverage)
