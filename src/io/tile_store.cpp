// A tile folder: writing the tiles of a prepared tiled build, reading its index back, and the
// tiled build on its files.

#include "skelgraph/tile_store.hpp"

#include "io/tiles_backend.hpp"

#include "skelgraph/file_util.hpp"
#include "skelgraph/io.hpp"
#include "skelgraph/meta_params.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace skelgraph {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "skelgraph tiles";
constexpr int kVersion = 1;

std::string tileName(std::size_t tile) {
  std::ostringstream name;
  name << "tile_" << std::setw(5) << std::setfill('0') << tile << ".pcd";
  return name.str();
}

json boxJson(const Aabb& box) {
  return {{"min", {box.min.x(), box.min.y(), box.min.z()}},
          {"max", {box.max.x(), box.max.y(), box.max.z()}}};
}

Aabb boxFrom(const json& j) {
  Aabb box;
  for (int a = 0; a < 3; ++a) {
    box.min[a] = j.at("min").at(a).get<double>();
    box.max[a] = j.at("max").at(a).get<double>();
  }
  return box;
}

json optionalJson(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

std::optional<double> optionalFrom(const json& j) {
  if (j.is_null()) return std::nullopt;
  return j.get<double>();
}

json indexJson(const TileStore& store) {
  json params = json::object();
  for (const auto& [name, text] : paramValuesJson(store.params)) params[name] = json::parse(text);
  json tiles = json::array();
  for (std::size_t t = 0; t < store.size(); ++t)
    tiles.push_back({{"file", store.files[t]}, {"points", store.tile_points[t]}});
  return {{"format", kFormat},
          {"version", kVersion},
          {"map", store.map},
          {"map_points", store.map_points},
          {"outliers_removed", store.outliers_removed},
          {"map_extent", boxJson(store.map_extent)},
          {"bounds", boxJson(store.bounds)},
          {"tile_size", store.tiles.tile_size},
          {"tile_overlap", *store.tiles.tile_overlap},
          {"layers",
           {{"floor", optionalJson(store.layers.floor)},
            {"ceiling", optionalJson(store.layers.ceiling)},
            {"canopy", optionalJson(store.layers.canopy)},
            {"z_low", store.layers.z_low},
            {"z_high", store.layers.z_high}}},
          {"notes", store.notes},
          {"params", params},
          {"tiles", tiles}};
}

TileStore storeFrom(const json& j, const std::string& folder) {
  if (j.value("format", "") != kFormat)
    throw std::runtime_error(std::string(kTileIndexName) + " is not a skelgraph tile index");
  if (j.value("version", 0) != kVersion) {
    throw std::runtime_error(std::string(kTileIndexName) + " is version " +
                             std::to_string(j.value("version", 0)) + "; this skelgraph reads " +
                             std::to_string(kVersion) + " (cut the map again)");
  }
  TileStore store;
  store.folder = folder;
  store.map = j.at("map").get<std::string>();
  store.map_points = j.at("map_points").get<std::size_t>();
  store.outliers_removed = j.at("outliers_removed").get<std::size_t>();
  store.map_extent = boxFrom(j.at("map_extent"));
  store.bounds = boxFrom(j.at("bounds"));
  store.tiles.tile_size = j.at("tile_size").get<double>();
  store.tiles.tile_overlap = j.at("tile_overlap").get<double>();
  if (!(store.tiles.tile_size > 0) || !std::isfinite(store.tiles.tile_size) ||
      !(*store.tiles.tile_overlap >= 0) || !std::isfinite(*store.tiles.tile_overlap) ||
      !store.bounds.isValid()) {
    throw std::runtime_error(std::string(kTileIndexName) +
                             ": the tile size, overlap or bounds are not valid");
  }
  const json& layers = j.at("layers");
  store.layers.floor = optionalFrom(layers.at("floor"));
  store.layers.ceiling = optionalFrom(layers.at("ceiling"));
  store.layers.canopy = optionalFrom(layers.at("canopy"));
  store.layers.z_low = layers.at("z_low").get<double>();
  store.layers.z_high = layers.at("z_high").get<double>();
  store.notes = j.at("notes").get<std::vector<std::string>>();
  RecordedParams recorded;
  for (const auto& [name, value] : j.at("params").items())
    recorded.emplace_back(name, value.dump());
  MetaParams read = paramsFromMeta(recorded);
  if (!read.ignored.empty()) {
    throw std::runtime_error("parameters this version cannot use (" + read.ignored.front() +
                             "): cut the map again");
  }
  store.params = read.params;
  for (const json& tile : j.at("tiles")) {
    store.files.push_back(tile.at("file").get<std::string>());
    store.tile_points.push_back(tile.at("points").get<std::size_t>());
  }
  if (store.size() != tileBoxes(store.bounds, store.tiles.tile_size).size())
    throw std::runtime_error(std::string(kTileIndexName) +
                             " lists another number of tiles than its grid has");
  return store;
}

// A folder a cut may write into: new, empty, an earlier cut (its index goes first, then the
// files it lists, so that no reader takes the old index for the new tiles), or what a cut
// that failed half-way left (tile files only).
void clearForCut(const fs::path& folder) {
  std::error_code error;
  if (!fs::exists(folder, error)) {
    if (!fs::create_directories(folder, error))
      throw std::runtime_error("cannot create the folder (" + error.message() + ")");
    return;
  }
  if (!fs::is_directory(folder)) throw std::runtime_error("exists and is not a folder");
  const auto is_tile_file = [](const fs::path& path) {
    return path.filename().string().rfind("tile_", 0) == 0 && path.extension() == ".pcd";
  };
  const fs::path index = folder / kTileIndexName;
  if (fs::exists(index)) {
    std::vector<std::string> listed;
    try {
      std::ifstream in(index);
      // Parsed into a variable: a range-for over a member of the parsed temporary would
      // outlive it.
      const json earlier = json::parse(in);
      for (const json& tile : earlier.at("tiles"))
        listed.push_back(tile.at("file").get<std::string>());
    } catch (const json::exception&) {
      throw std::runtime_error(std::string(kTileIndexName) +
                               " is not a tile index: name another folder");
    }
    fs::remove(index);
    for (const std::string& name : listed)
      if (is_tile_file(name)) fs::remove(folder / name);
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!is_tile_file(entry.path())) {
      throw std::runtime_error(
          "exists, is not empty and holds no earlier cut (tiles.json): name a new folder");
    }
  }
  // Tile files without an index: a cut that failed half-way.
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) fs::remove(entry.path());
}

// Columns of the grid: the tiles of its first row share its first tile's lower y.
std::size_t columnsOf(const std::vector<Aabb>& boxes) {
  std::size_t columns = 0;
  while (columns < boxes.size() && boxes[columns].min.y() == boxes.front().min.y()) ++columns;
  return std::max<std::size_t>(1, columns);
}

}  // namespace

std::string TileStore::tilePath(std::size_t tile) const {
  return (fs::path(folder) / files.at(tile)).string();
}

bool isTileStore(const std::string& path) {
  std::error_code error;
  return fs::is_directory(path, error) && fs::exists(fs::path(path) / kTileIndexName, error);
}

TileStore writeTileStore(const TiledBuildJob& job, const std::string& folder) {
  const auto failed = [&](const std::string& problem) {
    return std::runtime_error(folder + ": " + problem);
  };
  TileStore store;
  store.folder = folder;
  store.map = job.tiled.map_name;
  store.map_points = job.map.cloud.size();
  store.outliers_removed = job.map.outliers_removed;
  store.params = job.params;
  store.bounds = job.bounds;
  store.map_extent = job.tiled.build.map_extent.value_or(boundingBox(job.map.cloud));
  store.tiles.tile_size = job.tiled.tiles.tile_size;
  store.tiles.tile_overlap = tileOverlap(job.tiled.tiles, job.params);
  store.layers = job.map.layers;
  store.notes = job.notes;
  try {
    clearForCut(folder);
    const std::vector<Aabb> boxes = tileBoxes(job.bounds, store.tiles.tile_size);
    const std::size_t columns = columnsOf(boxes);
    store.files.resize(boxes.size());
    store.tile_points.resize(boxes.size());
    for (std::size_t first = 0; first < boxes.size(); first += columns) {
      const std::size_t last = std::min(boxes.size(), first + columns);
      // The row's points once, then each of its tiles' from them (the same points, in order).
      Aabb band = tilePointsRegion(job.bounds, first, job.params, store.tiles);
      for (std::size_t t = first; t < last; ++t) {
        const Aabb region = tilePointsRegion(job.bounds, t, job.params, store.tiles);
        band.min = band.min.cwiseMin(region.min);
        band.max = band.max.cwiseMax(region.max);
      }
      PointCloud row;
      for (const Vec3f& p : job.map.cloud.points) {
        if (p.y() >= band.min.y() && p.y() <= band.max.y()) row.points.push_back(p);
      }
      for (std::size_t t = first; t < last; ++t) {
        const PointCloud points = tilePoints(row, job.bounds, t, job.params, store.tiles);
        store.files[t] = tileName(t);
        store.tile_points[t] = points.size();
        savePcd(points, store.tilePath(t));
      }
    }
    writeFileAtomically((fs::path(folder) / kTileIndexName).string(),
                        indexJson(store).dump(1) + "\n");
  } catch (const fs::filesystem_error& e) {
    throw failed(e.code().message());
  } catch (const std::runtime_error& e) {
    throw failed(e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(folder + ": " + e.what());
  }
  return store;
}

TileStore openTileStore(const std::string& folder) {
  const fs::path index = fs::path(folder) / kTileIndexName;
  std::ifstream in(index);
  if (!in) {
    throw std::runtime_error(folder + ": no " + std::string(kTileIndexName) +
                             " (cut a map into this folder first: skelgraph tile MAP -o " + folder +
                             " --tile-size T)");
  }
  try {
    // Absolute: a store handed to a worker elsewhere (pickled) still finds its files.
    TileStore store = storeFrom(json::parse(in), fs::absolute(folder).string());
    for (std::size_t t = 0; t < store.size(); ++t)
      if (!fs::exists(store.tilePath(t))) throw std::runtime_error(store.files[t] + " is missing");
    return store;
  } catch (const json::exception& e) {
    throw std::runtime_error(folder + ": " + kTileIndexName + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(folder + ": " + e.what());
  }
}

PointCloud loadStoreTile(const TileStore& store, std::size_t tile, std::size_t memory_limit_bytes) {
  if (tile >= store.size()) {
    throw std::invalid_argument("tile " + std::to_string(tile) + ": the folder has " +
                                std::to_string(store.size()) + " tiles");
  }
  if (store.tile_points[tile] == 0) return {};  // an empty PCD is no map to the loader
  checkMemoryLimit("tile " + std::to_string(tile) + "'s points",
                   store.tile_points[tile] * sizeof(Vec3f), memory_limit_bytes);
  LoadOptions load;
  load.memory_limit_bytes = memory_limit_bytes;
  PointCloud points = loadMap(store.tilePath(tile), load);
  if (points.size() != store.tile_points[tile]) {
    throw std::runtime_error(store.tilePath(tile) + ": holds " + std::to_string(points.size()) +
                             " points, the index says " + std::to_string(store.tile_points[tile]));
  }
  return points;
}

TiledBuildOptions tiledOptions(const TileStore& store, const StoreBuildOptions& options) {
  TiledBuildOptions tiled;
  tiled.tiles = store.tiles;
  tiled.tiles.workers = options.workers;
  tiled.tiles.reverse_order = options.reverse_order;
  tiled.backend = options.backend;
  tiled.map_name = store.map;
  tiled.build.threads = options.threads;
  tiled.build.memory_limit_bytes = options.memory_limit_bytes;
  tiled.build.map_extent = store.map_extent;
  return tiled;
}

SkeletonGraph buildStoreTile(const TileStore& store, std::size_t tile,
                             const StoreBuildOptions& options) {
  return buildTileGraphOn(loadStoreTile(store, tile, options.memory_limit_bytes), store.bounds,
                          tile, store.params, tiledOptions(store, options));
}

namespace {

MapBuildResult withStoreMap(BuildResult built, const TileStore& store) {
  MapBuildResult out;
  static_cast<BuildResult&>(out) = std::move(built);
  out.map.name = store.map;
  out.map.report.format = "tiles";
  out.map.report.points_read = store.map_points;
  out.map.outliers_removed = store.outliers_removed;
  out.map.layers = store.layers;
  out.backend = io_detail::tilesBackend(store.map_points);
  out.notes = store.notes;
  return out;
}

// Each tile's points from its file.
TilePointsSource storePoints(const TileStore& store, const StoreBuildOptions& options) {
  return [&store, limit = options.memory_limit_bytes](std::size_t t) {
    return loadStoreTile(store, t, limit);
  };
}

}  // namespace

MapBuildResult buildFromTileStore(const TileStore& store, const StoreBuildOptions& options) {
  const TilePointsSource points = storePoints(store, options);
  return withStoreMap(
      buildTiledFrom(points, store.bounds, store.params, tiledOptions(store, options)), store);
}

MapBuildResult finishTileStore(const TileStore& store, const std::vector<SkeletonGraph>& tiles,
                               const StoreBuildOptions& options) {
  const TilePointsSource points = storePoints(store, options);
  return withStoreMap(
      stitchTileGraphs(tiles, points, store.bounds, store.params, tiledOptions(store, options)),
      store);
}

}  // namespace skelgraph
