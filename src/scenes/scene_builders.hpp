#pragma once
// One builder per scene (maze.cpp, office.cpp, ...); generateScene picks one by name.
// Each receives the options with size already resolved to the scene's default if it was 0.

#include "skelgraph/scenes.hpp"

namespace skelgraph::scenes_detail {

Scene buildMaze(const SceneOptions& options);
Scene buildOffice(const SceneOptions& options);
Scene buildMultistorey(const SceneOptions& options);
Scene buildCave(const SceneOptions& options);
Scene buildForest(const SceneOptions& options);
Scene buildCampus(const SceneOptions& options);

}  // namespace skelgraph::scenes_detail
