// Conversions between numpy arrays and the library's types, and file-error translation.

#include "common.hpp"

#include "skelgraph/io.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>

namespace skelgraph::python {

namespace {

std::string shapeText(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  s << (a.ndim() == 1 ? ",)" : ")");
  return s.str();
}

// np.asarray(value) with a numeric (integer or floating) dtype, or TypeError.
py::array numericArray(const py::handle& value, const std::string& what,
                       const std::string& expected) {
  py::array raw = py::array::ensure(value);
  if (!raw) throw py::type_error(what + ": expected " + expected);
  const char kind = raw.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(what + ": expected " + expected + ", got an array of dtype " +
                         py::str(raw.dtype()).cast<std::string>());
  }
  return raw;
}

std::string pointText(const float* p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ", " << p[2] << ")";
  return s.str();
}

}  // namespace

PointCloud cloudFromArray(const py::handle& points, const char* what) {
  static_assert(sizeof(Vec3f) == 3 * sizeof(float), "Vec3f must be three packed floats");
  using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;
  const std::string name(what);
  const py::array raw = numericArray(points, name, "an (N, 3) array of numbers");
  if (raw.ndim() != 2 || raw.shape(1) != 3) {
    throw py::value_error(name + ": expected an (N, 3) array of x, y, z rows, got shape " +
                          shapeText(raw));
  }
  // No copy when the input already is C-contiguous float32.
  const FloatArray array = FloatArray::ensure(raw);
  if (!array) throw py::error_already_set();
  const std::size_t n = static_cast<std::size_t>(array.shape(0));
  const float* data = array.data();
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = data + 3 * i;
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) {
        throw py::value_error(name + ": row " + std::to_string(i) +
                              " has a non-finite coordinate " + pointText(p) +
                              "; drop NaN/inf rows first (the map loaders skip them)");
      }
      if (std::fabs(p[k]) > 1e6f) {
        throw py::value_error(name + ": row " + std::to_string(i) +
                              " has a coordinate beyond 1e6 m " + pointText(p));
      }
    }
  }
  PointCloud cloud;
  cloud.points.resize(n);
  if (n > 0) std::memcpy(static_cast<void*>(cloud.points.data()), data, n * sizeof(Vec3f));
  return cloud;
}

Vec3 vec3FromObject(const py::handle& value, const char* what, bool require_finite) {
  const std::string name(what);
  const std::string expected = "three numbers (x, y, z)";
  const py::array raw = numericArray(value, name, expected);
  if (raw.ndim() != 1 || raw.shape(0) != 3) {
    throw py::value_error(name + ": expected " + expected + ", got shape " + shapeText(raw));
  }
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (!array) throw py::error_already_set();
  const Vec3 v(array.data()[0], array.data()[1], array.data()[2]);
  if (require_finite && !v.allFinite()) {
    throw py::value_error(name + ": values must be finite");
  }
  return v;
}

Aabb boundsFromObject(const py::handle& value) {
  const std::string expected = "((xmin, ymin, zmin), (xmax, ymax, zmax)) or six numbers";
  const py::array raw = numericArray(value, "bounds", expected);
  const bool pair = raw.ndim() == 2 && raw.shape(0) == 2 && raw.shape(1) == 3;
  const bool flat = raw.ndim() == 1 && raw.shape(0) == 6;
  if (!pair && !flat) {
    throw py::value_error("bounds: expected " + expected + ", got shape " + shapeText(raw));
  }
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (!array) throw py::error_already_set();
  const double* d = array.data();
  Aabb box{{d[0], d[1], d[2]}, {d[3], d[4], d[5]}};
  if (!box.min.allFinite() || !box.max.allFinite()) {
    throw py::value_error("bounds: values must be finite");
  }
  return box;
}

py::array readOnly(py::array array) {
  array.attr("flags").attr("writeable") = false;
  return array;
}

py::array cloudView(const PointCloud& cloud, py::handle owner) {
  const auto n = static_cast<py::ssize_t>(cloud.size());
  if (n == 0) return readOnly(py::array_t<float>(std::vector<py::ssize_t>{0, 3}));
  py::array view(py::dtype::of<float>(), {n, py::ssize_t{3}},
                 {static_cast<py::ssize_t>(sizeof(Vec3f)), static_cast<py::ssize_t>(sizeof(float))},
                 cloud.points.front().data(), owner);
  return readOnly(std::move(view));
}

py::array cloudCopy(const PointCloud& cloud) {
  const auto n = static_cast<py::ssize_t>(cloud.size());
  py::array_t<float> out({n, py::ssize_t{3}});
  if (n > 0) std::memcpy(out.mutable_data(), cloud.points.data(), cloud.size() * sizeof(Vec3f));
  return out;
}

py::array vec3Array(const Vec3& v) {
  py::array_t<double> out(3);
  for (int k = 0; k < 3; ++k) out.mutable_data()[k] = v[k];
  return out;
}

bool asPath(const py::handle& value, std::string& out) {
  const bool pathlike = py::isinstance<py::str>(value) || py::isinstance<py::bytes>(value) ||
                        py::hasattr(value, "__fspath__");
  if (!pathlike) return false;
  out = py::module_::import("os").attr("fsdecode")(value).cast<std::string>();
  return true;
}

void withFileErrors(const std::string& path, bool reading, const std::function<void()>& work) {
  try {
    work();
  } catch (const MemoryLimitError&) {
    throw;  // not a file error: RuntimeError (module.cpp)
  } catch (const std::runtime_error& e) {
    std::error_code ec;
    const bool missing = reading && !std::filesystem::exists(path, ec);
    PyErr_SetString(missing ? PyExc_FileNotFoundError : PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

PointCloud loadMap(const std::string& path, const LoadOptions& options) {
  PointCloud cloud;
  withFileErrors(path, true, [&] {
    py::gil_scoped_release release;
    cloud = skelgraph::loadMap(path, options);
  });
  return cloud;
}

MapSetupOptions setupOptions(const std::string& unknown, bool remove_outliers,
                             double memory_limit_mb) {
  if (!(memory_limit_mb > 0) || !std::isfinite(memory_limit_mb))
    throw std::invalid_argument("memory_limit_mb must be > 0");
  MapSetupOptions setup;
  setup.unknown = parseUnknownSpace(unknown);
  setup.remove_outliers = remove_outliers;
  setup.memory_limit_bytes = megabytesToBytes(memory_limit_mb);
  return setup;
}

SkeletonParams paramsFromObject(const py::handle& params) {
  if (params.is_none()) return SkeletonParams{};
  if (py::isinstance<PyParams>(params)) return params.cast<const PyParams&>().value;
  if (py::isinstance<py::str>(params)) return preset(params.cast<std::string>());
  throw py::type_error("params: expected a skelgraph.Params, a preset name or None, got " +
                       py::str(py::type::handle_of(params)).cast<std::string>());
}

py::tuple boundsTuple(const Aabb& box) {
  return py::make_tuple(py::make_tuple(box.min.x(), box.min.y(), box.min.z()),
                        py::make_tuple(box.max.x(), box.max.y(), box.max.z()));
}

}  // namespace skelgraph::python
