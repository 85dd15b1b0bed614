// skelgraph info MAP: what a map file holds and how build would set it up (format, counts,
// extent, resolution, floor and ceiling, suggested bounds), for people or (--json) scripts.

#include "cli_common.hpp"
#include "commands.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

namespace skelgraph::cli {

namespace {

struct InfoArgs {
  std::string map;
  ParamOptions params;
  MapOptions map_options;
  bool json = false;
};

nlohmann::ordered_json vec3Json(const Vec3& v) {
  return {v.x(), v.y(), v.z()};
}

nlohmann::ordered_json optionalJson(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

std::string optionalText(const std::optional<double>& v, const char* missing) {
  if (!v) return missing;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f m", *v);
  return buf;
}

void runInfo(const InfoArgs& args) {
  const SkeletonParams params = args.params.resolve();
  const PreparedMap map = loadMapForBuild(args.map, params, args.map_options);
  const Aabb extent = boundingBox(map.cloud);
  const double resolution = estimateResolution(map.cloud);
  const LoadReport& r = map.report;
  if (args.json) {
    nlohmann::ordered_json j;
    j["map"] = args.map;
    j["format"] = r.format;
    j["points"] = map.cloud.size();
    j["points_read"] = r.points_read;
    j["points_skipped"] = r.points_skipped;
    j["triangles"] = r.triangles;
    if (r.triangles > 0) j["surface_area_m2"] = r.surface_area;
    if (r.format.rfind("octomap", 0) == 0) {
      j["octree"] = {{"resolution", r.octree_resolution},
                     {"occupied_leaves", r.occupied_leaves},
                     {"free_leaves", r.free_leaves},
                     {"unknown_border_voxels", r.unknown_border_voxels},
                     {"unknown_gap_voxels", r.unknown_gap_voxels},
                     {"unknown", args.map_options.unknown}};
    }
    j["outliers_removed"] = map.outliers_removed;
    j["extent"] = {{"min", vec3Json(extent.min)}, {"max", vec3Json(extent.max)}};
    j["resolution_m"] = resolution;
    j["floor_z"] = optionalJson(map.layers.floor);
    j["ceiling_z"] = optionalJson(map.layers.ceiling);
    j["canopy_z"] = optionalJson(map.layers.canopy);
    j["suggested_bounds"] = {{"min", vec3Json(map.suggested_bounds.min)},
                             {"max", vec3Json(map.suggested_bounds.max)}};
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("map:        %s\n", args.map.c_str());
  std::printf("format:     %s\n", r.format.c_str());
  std::printf("points:     %zu", map.cloud.size());
  if (r.triangles > 0)
    std::printf(" (sampled on %zu triangles, %.1f m^2, from %zu vertices)", r.triangles,
                r.surface_area, r.points_read);
  std::printf("\n");
  if (r.points_skipped > 0) std::printf("skipped:    %zu non-finite points\n", r.points_skipped);
  if (map.outliers_removed > 0) std::printf("outliers:   %zu removed\n", map.outliers_removed);
  if (r.format.rfind("octomap", 0) == 0)
    std::printf(
        "octree:     %.3f m leaves, %zu occupied, %zu free, %zu unknown border voxels, %zu "
        "in gaps left free (unknown = %s)\n",
        r.octree_resolution, r.occupied_leaves, r.free_leaves, r.unknown_border_voxels,
        r.unknown_gap_voxels, args.map_options.unknown.c_str());
  std::printf("extent:     %s .. %s\n", formatVec3(extent.min).c_str(),
              formatVec3(extent.max).c_str());
  const Vec3 size = extent.extent();
  std::printf("size:       %.2f x %.2f x %.2f m\n", size.x(), size.y(), size.z());
  std::printf("resolution: %.3f m (median nearest-neighbour spacing)\n", resolution);
  std::printf("floor:      %s\n", optionalText(map.layers.floor, "none found").c_str());
  std::printf("ceiling:    %s\n", optionalText(map.layers.ceiling, "none found").c_str());
  if (map.layers.canopy)
    std::printf("canopy:     %s (underside; the bounds stop below it)\n",
                optionalText(map.layers.canopy, "").c_str());
  std::printf(
      "bounds:     %s (suggested: --bounds %s)\n",
      (formatVec3(map.suggested_bounds.min) + " .. " + formatVec3(map.suggested_bounds.max))
          .c_str(),
      (formatVec3(map.suggested_bounds.min) + "," + formatVec3(map.suggested_bounds.max)).c_str());
}

}  // namespace

void registerInfoCommand(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Describe a map: format, point and triangle counts, points skipped, extent, resolution\n"
      "(median nearest-neighbour spacing), floor and ceiling heights found in the height\n"
      "histogram, and the bounds build would use. Meshes are sampled as build samples them\n"
      "(--preset sets the resolution).\n"
      "Example: skelgraph info scan.pcd --json");
  cmd->add_option("MAP", args->map, "map file (.pcd, .ply, .obj, .stl, .xyz/.txt, .bt/.ot)")
      ->required();
  args->params.addTo(*cmd);
  args->map_options.addTo(*cmd, "", true);
  cmd->add_flag("--json", args->json, "print the description as JSON");
  cmd->callback([args] { runInfo(*args); });
}

}  // namespace skelgraph::cli
