// The skeleton of the generated maze, built through the installed library (what
// `skelgraph demo` does, without the files). Prints the graph's size; exits 1 if it is empty.
//   skelgraph_consumer [MAZE_SIZE_M]      (0 or nothing: the maze's default, 60 m)
#include <skelgraph/params.hpp>
#include <skelgraph/pipeline.hpp>
#include <skelgraph/scenes.hpp>

#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  skelgraph::SceneOptions options;
  if (argc > 1) options.size = std::atof(argv[1]);
  const skelgraph::Scene scene = skelgraph::generateScene("maze", options);

  skelgraph::PipelineOptions pipeline;
  pipeline.bounds = scene.bounds;
  const skelgraph::BuildResult result =
      skelgraph::buildFromCloud(scene.cloud, skelgraph::preset(scene.preset), pipeline);
  const skelgraph::SkeletonGraph& graph = result.graph;
  std::cout << scene.cloud.size() << " points: " << graph.vertices.size() << " vertices, "
            << graph.edges.size() << " edges\n";
  return graph.vertices.empty() || graph.edges.empty() ? EXIT_FAILURE : EXIT_SUCCESS;
}
