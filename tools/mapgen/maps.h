// The maps marblebot-mapgen writes: their layouts as data.
#pragma once

#include <vector>

#include "map_spec.h"

namespace marblebot::mapgen {

MapSpec bigWorld();    // office floor, 84 x 56 m, 19 rooms
MapSpec smallWorld();  // 20 x 15 m, 5 rooms
MapSpec emptyBoxFixture();
MapSpec corridorFixture();
MapSpec lRoomFixture();
MapSpec mazeFixture();
MapSpec deadEndFixture();

// Every map, in the order they are written.
std::vector<MapSpec> allMaps();

}  // namespace marblebot::mapgen
