# rooms module: decomposition + coverage against an independent line-of-sight check, route
# ordering against brute force and Held-Karp, geodesic distances against hand geometry.
marblebot_test(decomposition_test SOURCES decomposition_test.cpp LIBS marblebot::rooms marblebot::map)
marblebot_test(route_test SOURCES route_test.cpp LIBS marblebot::rooms marblebot::map)
