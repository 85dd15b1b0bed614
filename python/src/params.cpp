// skelgraph.Params: every field of SkeletonParams as an attribute, generated from
// paramTable(), so a new parameter appears here without touching the binding.

#include "common.hpp"

#include <pybind11/stl.h>

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace skelgraph::python {

namespace {

const ParamInfo* findInfo(std::string_view name) {
  for (const ParamInfo& info : paramTable()) {
    if (info.name == name) return &info;
  }
  return nullptr;
}

py::object fieldValue(const SkeletonParams& params, const std::string& name) {
  for (const auto& [key, value] : paramValues(params)) {
    if (key == name) return std::visit([](auto v) { return py::cast(v); }, value);
  }
  throw py::attribute_error("no parameter '" + name + "'");
}

double numericValue(const SkeletonParams& params, const std::string& name) {
  for (const auto& [key, value] : paramValues(params)) {
    if (key == name) return std::visit([](auto v) { return static_cast<double>(v); }, value);
  }
  return std::nan("");
}

bool isBool(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return true;
  static const py::object numpy_bool = py::module_::import("numpy").attr("bool_");
  return py::isinstance(value, numpy_bool);
}

// The value as the text setParam parses, so that parsing and its messages are the library's
// (the same as `--set key=value`): bools as true/false, integers exactly, floats in their
// shortest round-trip form, strings as given.
std::string valueText(const std::string& name, const py::handle& value) {
  if (isBool(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::hasattr(value, "__index__")) {
    const auto integer = py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()));
    if (!integer) throw py::error_already_set();
    return py::str(integer).cast<std::string>();
  }
  if (py::isinstance<py::float_>(value) || py::hasattr(value, "__float__")) {
    const double v = value.cast<double>();
    char buffer[64];
    const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, v);
    if (error != std::errc()) throw py::value_error("cannot format " + std::to_string(v));
    return std::string(buffer, end);
  }
  throw py::type_error("parameter '" + name + "': expected a number, a bool or a string, got " +
                       py::str(py::type::handle_of(value)).cast<std::string>());
}

bool inRange(const ParamInfo& info, double v) {
  const bool above = v > info.min_value || (info.min_inclusive && v == info.min_value);
  const bool below = v < info.max_value || (info.max_inclusive && v == info.max_value);
  return above && below;  // false for NaN
}

// Parses and range-checks one field (ValueError with the library's message); the fields'
// joint rules (max_ray_length > search_margin, ...) are checked by validate() and build().
void setField(SkeletonParams& params, const std::string& name, const py::handle& value) {
  const std::string text = valueText(name, value);
  SkeletonParams updated = params;
  setParam(updated, name, text);  // unknown name or unparsable value: std::invalid_argument
  const ParamInfo* info = findInfo(name);
  if (info != nullptr && !inRange(*info, numericValue(updated, name))) {
    // All other fields at their (valid) defaults, so validate() names this one, in its words.
    SkeletonParams probe;
    setParam(probe, name, text);
    probe.validate();
    throw std::invalid_argument("parameter '" + name + "' = " + text +
                                " is out of range: allowed " + formatRange(*info));
  }
  params = updated;
}

void applyKwargs(SkeletonParams& params, const py::kwargs& overrides) {
  for (const auto& [key, value] : overrides) setField(params, key.cast<std::string>(), value);
}

py::dict toDict(const SkeletonParams& params) {
  py::dict out;
  for (const auto& [name, value] : paramValues(params)) {
    out[py::str(name)] = std::visit([](auto v) { return py::cast(v); }, value);
  }
  return out;
}

bool equal(const SkeletonParams& a, const SkeletonParams& b) {
  return paramValuesJson(a) == paramValuesJson(b);
}

std::string reprOf(const SkeletonParams& params) {
  std::string out = "Params(";
  bool first = true;
  for (const auto& [name, text] : paramValuesJson(params)) {
    out += (first ? "" : ", ") + name + "=" +
           (text == "true"    ? "True"
            : text == "false" ? "False"
                              : text);
    first = false;
  }
  return out + ")";
}

std::string fieldDoc(const ParamInfo& info) {
  const SkeletonParams defaults;
  std::string doc = info.doc + " (" + info.type + (info.unit.empty() ? "" : ", " + info.unit) +
                    "; allowed " + formatRange(info) + "; default " +
                    py::repr(fieldValue(defaults, info.name)).cast<std::string>() + ")";
  return doc;
}

}  // namespace

void bindParams(py::module_& m) {
  py::class_<PyParams> cls(m, "Params", R"doc(
Parameters of the skeleton algorithm (skelgraph::SkeletonParams), one attribute per field.

    Params()                         the defaults (the paper's maze values)
    Params("maze", search_margin=0.3) a preset, then overrides
    Params.preset("cave")            a preset

Setting an attribute parses and range-checks that one value and raises ValueError with the
library's message; rules between fields (max_ray_length > search_margin, ...) are checked by
validate() and by build(). Strings are parsed like `skelgraph build --set key=value`.
)doc");

  cls.def(py::init([](const std::optional<std::string>& preset_name, const py::kwargs& overrides) {
            PyParams p;
            if (preset_name) p.value = preset(*preset_name);
            applyKwargs(p.value, overrides);
            return p;
          }),
          py::arg("preset") = py::none(),
          "Params(preset=None, **overrides): a preset (default: the defaults), then each "
          "override by name.");

  for (const ParamInfo& info : paramTable()) {
    const std::string name = info.name;
    cls.def_property(
        name.c_str(), [name](const PyParams& p) { return fieldValue(p.value, name); },
        [name](PyParams& p, const py::object& value) { setField(p.value, name, value); },
        fieldDoc(info).c_str());
  }

  cls.def_static(
         "preset", [](const std::string& name) { return PyParams{preset(name)}; }, py::arg("name"),
         "The named preset; ValueError (listing the valid names) if unknown.")
      .def_static(
          "presets",
          [] {
            py::dict out;
            for (const std::string& name : presetNames())
              out[py::str(name)] = presetDescription(name);
            return out;
          },
          "Preset names and what each is for, as a dict.")
      .def_static(
          "table",
          [] {
            py::list out;
            const SkeletonParams defaults;
            for (const ParamInfo& info : paramTable()) {
              py::dict row;
              row["name"] = info.name;
              row["type"] = info.type;
              row["unit"] = info.unit;
              row["min"] = info.min_value;
              row["max"] = info.max_value;
              row["min_inclusive"] = info.min_inclusive;
              row["max_inclusive"] = info.max_inclusive;
              row["range"] = formatRange(info);
              row["default"] = fieldValue(defaults, info.name);
              row["doc"] = info.doc;
              out.append(std::move(row));
            }
            return out;
          },
          "Every parameter's description (name, type, unit, range, default, doc), in order.")
      .def(
          "validate", [](const PyParams& p) { p.value.validate(); },
          "Checks every range and the rules between fields; ValueError names the first problem.")
      .def(
          "replace",
          [](const PyParams& p, const py::kwargs& overrides) {
            PyParams copy = p;
            applyKwargs(copy.value, overrides);
            return copy;
          },
          "A copy with the given fields changed: Params.preset('maze').replace(search_margin=0.3).")
      .def(
          "to_dict", [](const PyParams& p) { return toDict(p.value); },
          "name -> value for every field, in table order.")
      .def(
          "copy", [](const PyParams& p) { return p; }, "An independent copy.")
      .def(
          "__copy__", [](const PyParams& p) { return p; }, "copy.copy(): an independent copy.")
      .def(
          "__deepcopy__", [](const PyParams& p, const py::object&) { return p; },
          "copy.deepcopy(): an independent copy (the fields are plain values).")
      .def(
          "__eq__",
          [](const PyParams& a, const py::object& b) -> py::object {
            if (!py::isinstance<PyParams>(b))
              return py::reinterpret_borrow<py::object>(Py_NotImplemented);
            return py::bool_(equal(a.value, b.cast<const PyParams&>().value));
          },
          "Equal when every field is equal.")
      .def(
          "__repr__", [](const PyParams& p) { return reprOf(p.value); },
          "Params(name=value, ...) with every field, in table order.")
      .def(py::pickle([](const PyParams& p) { return toDict(p.value); },
                      [](const py::dict& state) {
                        PyParams p;
                        for (const auto& [key, value] : state)
                          setField(p.value, key.cast<std::string>(), value);
                        return p;
                      }));
  cls.attr("__hash__") = py::none();
}

}  // namespace skelgraph::python
