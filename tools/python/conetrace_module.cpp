// The Python extension conetrace._conetrace: the nanobind gateway (the only file that
// includes nanobind). It exposes the shared option table, scenes loaded from a file or a
// text, renders into NumPy arrays with the stats JSON, and the image writers; the package's
// Python code (tools/python/conetrace/) turns the table into keywords.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/shared_ptr.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/unique_ptr.h>
#include <nanobind/stl/vector.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>

#include "core/image_io/image_io.h"
#include "core/scene.h"
#include "core/source_loc.h"
#include "core/util/resource_limits.h"
#include "core/util/stats.h"
#include "shading/color.h"
#include "shading/integrator.h"
#include "tools/render_api/frame_renderer.h"
#include "tools/render_api/render_job.h"
#include "tools/render_api/render_settings.h"
#include "tools/render_api/stats_report.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace ct::py {

namespace {

// A loaded scene, with what its loading was told (its name for the stats, its memory limit
// for the renders) and how long it took.
struct LoadedScene {
  LoadedScene() = default;
  LoadedScene(const LoadedScene&) = delete;
  LoadedScene& operator=(const LoadedScene&) = delete;

  Scene scene;
  std::string name;
  uint64_t max_memory = 0;
  double load_s = 0;
};

// One render's film, counters and stats JSON, shared with the arrays that view the film.
struct Rendered {
  Rendered(RenderResult r, std::string stats) : result(std::move(r)), stats_json(std::move(stats)) {}
  Rendered(const Rendered&) = delete;  // the film is large: shared, never copied
  Rendered& operator=(const Rendered&) = delete;

  RenderResult result;
  std::string stats_json;
};

// The load options from the keywords of load(): every table entry whose scope is `load`.
SceneLoadOptions load_options(const nb::dict& options, const std::map<std::string, std::string>& defines,
                              uint64_t* max_memory);

api::OptionValue option_value(const api::OptionSpec& spec, nb::handle v) {
  const bool is_bool = PyBool_Check(v.ptr()), is_int = PyLong_Check(v.ptr()) && !is_bool;
  switch (spec.type) {
    case api::OptionType::flag:
      if (is_bool) return v.ptr() == Py_True;
      break;
    case api::OptionType::integer:
      if (is_int) return nb::cast<long long>(v);
      break;
    case api::OptionType::real:
      if (is_int || PyFloat_Check(v.ptr())) return nb::cast<double>(v);
      break;
    case api::OptionType::choice:
    case api::OptionType::text:
      if (nb::isinstance<nb::str>(v)) return nb::cast<std::string>(v);
      break;
    case api::OptionType::text_list: return nb::cast<std::vector<std::string>>(v);
  }
  static const char* kExpected[] = {"a bool", "an int", "a number", "a str", "a str", "a list of str"};
  throw nb::type_error((spec.name + ": expected " + kExpected[static_cast<int>(spec.type)] + ", got " +
                        nb::cast<std::string>(nb::str(v.type().attr("__name__"))))
                           .c_str());
}

// Sets the settings from keywords, each of which must name a table entry of `scope`.
void apply_options(api::RenderSettings& s, const nb::dict& options, api::OptionScope scope) {
  for (auto [key, value] : options) {
    const std::string name = nb::cast<std::string>(key);
    const api::OptionSpec* spec = api::find_option(name);
    if (!spec || spec->scope != scope) throw nb::type_error(("unexpected keyword argument '" + name + "'").c_str());
    api::set_option(s, *spec, option_value(*spec, value), name);
  }
}

SceneLoadOptions load_options(const nb::dict& options, const std::map<std::string, std::string>& defines,
                              uint64_t* max_memory) {
  api::RenderSettings s;
  apply_options(s, options, api::OptionScope::load);
  *max_memory = api::max_memory_bytes(s.max_memory);
  SceneLoadOptions lo = api::load_options(s, *max_memory);
  lo.defines = defines;
  return lo;
}

std::unique_ptr<LoadedScene> load_file(const std::string& path, const std::map<std::string, std::string>& defines,
                                       const nb::dict& options) {
  auto loaded = std::make_unique<LoadedScene>();
  const SceneLoadOptions lo = load_options(options, defines, &loaded->max_memory);
  Stopwatch clock;
  loaded->scene = load_scene(path, lo);
  loaded->load_s = clock.seconds();
  loaded->name = path;
  return loaded;
}

std::unique_ptr<LoadedScene> load_text(const std::string& text, const std::string& name,
                                       const std::map<std::string, std::string>& defines, const nb::dict& options) {
  auto loaded = std::make_unique<LoadedScene>();
  const SceneLoadOptions lo = load_options(options, defines, &loaded->max_memory);
  Stopwatch clock;
  loaded->scene = load_scene_text(text, name, lo);
  loaded->load_s = clock.seconds();
  loaded->name = name;
  return loaded;
}

// The render keywords, over the scene's own defaults ("render" in its JSON), as resolved
// settings, checked as the CLI checks them.
api::RenderSettings render_settings(const Scene& scene, const nb::dict& options) {
  api::RenderSettings s;
  apply_options(s, options, api::OptionScope::render);
  api::apply_scene_defaults(scene, s);
  api::resolve(s);
  RenderOptions& o = s.options;
  if (!s.res.empty()) api::parse_resolution(s.res, &o.width, &o.height);
  api::check_mode_options(s);
  return s;
}

// The render with its stats JSON (the --stats code).
std::shared_ptr<Rendered> rendered(const LoadedScene& loaded, const api::RenderSettings& s, const Accel& accel,
                                   double build_s, RenderResult result) {
  api::RunReport report;
  report.scene_path = loaded.name;
  report.options = s.options;
  report.accel_requested = s.accel;
  report.ray_precision = s.ray_precision;
  report.accel = &accel;
  report.load_s = loaded.load_s;
  report.build_s = build_s;
  report.render_s = result.render_s;
  report.peak_rss_mib = peak_rss_mib();
  std::string stats = api::stats_json_text(report, loaded.scene, result);
  return std::make_shared<Rendered>(std::move(result), std::move(stats));
}

// Ctrl-C in a render on Python's main thread: while `work` (which must not touch Python)
// runs without the GIL, SIGINT sets `cancel` (RenderOptions::cancel: the tile loop stops
// between tiles) rather than reaching Python's handler, which gets it once the render has
// stopped (PyErr_SetInterrupt): KeyboardInterrupt by default, or whatever the program set
// (and KeyboardInterrupt anyway if that did not raise: the render is cut short). Signals
// reach Python's main thread only, so elsewhere nothing changes; nor where SIGINT is
// ignored or at its default. No thread and no polling: nothing added to a small render.
std::atomic<std::atomic<bool>*> g_sigint_cancel{nullptr};
std::atomic<bool> g_sigint_seen{false};
static_assert(std::atomic<std::atomic<bool>*>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the SIGINT handler may only touch lock-free atomics");

extern "C" void cancel_on_sigint(int) {
  g_sigint_seen.store(true);
  if (std::atomic<bool>* c = g_sigint_cancel.load()) c->store(true);
}

bool on_python_main_thread() {
  const nb::module_ threading = nb::module_::import_("threading");
  return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

template <class Work>
auto interruptible(std::atomic<bool>& cancel, Work work) -> decltype(work()) {
  struct sigaction python_handler {};
  bool installed = false;
  if (on_python_main_thread() && sigaction(SIGINT, nullptr, &python_handler) == 0 &&
      python_handler.sa_handler != SIG_IGN && python_handler.sa_handler != SIG_DFL) {
    struct sigaction ours {};
    ours.sa_handler = cancel_on_sigint;
    sigemptyset(&ours.sa_mask);
    g_sigint_seen.store(false);
    g_sigint_cancel.store(&cancel);
    installed = sigaction(SIGINT, &ours, nullptr) == 0;
  }
  struct Restore {  // Python's handler back, whatever `work` throws
    bool installed;
    const struct sigaction& handler;
    ~Restore() {
      if (!installed) return;
      sigaction(SIGINT, &handler, nullptr);
      g_sigint_cancel.store(nullptr);
    }
  };
  std::optional<decltype(work())> result;
  {
    const Restore restore{installed, python_handler};
    nb::gil_scoped_release release;
    result.emplace(work());
  }
  if (installed && g_sigint_seen.load()) {
    PyErr_SetInterrupt();
    if (PyErr_CheckSignals() == 0) PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw nb::python_error();
  }
  return std::move(*result);
}

std::shared_ptr<Rendered> render(const LoadedScene& loaded, const nb::dict& options) {
  api::RenderSettings s = render_settings(loaded.scene, options);
  std::atomic<bool> cancel{false};
  s.options.cancel = &cancel;
  return interruptible(cancel, [&] {
    const api::PreparedRender prepared = api::prepare_render(loaded.scene, s, loaded.max_memory, true, false);
    const RenderSetup setup(loaded.scene, *prepared.accel, prepared.camera, s.options);
    RenderResult result = ct::render(setup, nullptr);
    return rendered(loaded, s, *prepared.accel, prepared.build_s, std::move(result));
  });
}

// A batch's renderer (tools/render_api/frame_renderer.h): the scene it renders is kept
// alive by the binding (keep_alive), its accelerator built once for every frame.
struct Frames {
  Frames(LoadedScene& scene, api::RenderSettings s, std::vector<CameraSpec> path)
      : loaded(scene), settings(cancellable(std::move(s), &cancel)),
        renderer(scene.scene, settings, scene.max_memory, std::move(path)) {}
  static api::RenderSettings cancellable(api::RenderSettings s, const std::atomic<bool>* flag) {
    s.options.cancel = flag;
    return s;
  }
  LoadedScene& loaded;
  std::atomic<bool> cancel{false};  // set by Ctrl-C in a frame's render (interruptible); reset per frame
  api::RenderSettings settings;
  api::FrameRenderer renderer;
  bool build_reported = false;  // by the first frame rendered, whichever it is
};

CameraSpec camera_spec(const CameraSpec& base, const nb::dict& d);

std::unique_ptr<Frames> frames(LoadedScene& loaded, const nb::dict& options, const nb::list& cameras) {
  api::RenderSettings s = render_settings(loaded.scene, options);
  std::vector<CameraSpec> path;
  for (nb::handle c : cameras) path.push_back(camera_spec(loaded.scene.camera, nb::cast<nb::dict>(c)));
  nb::gil_scoped_release release;
  return std::make_unique<Frames>(loaded, std::move(s), std::move(path));
}

std::shared_ptr<Rendered> render_frame(Frames& f, size_t i) {
  f.cancel.store(false, std::memory_order_relaxed);
  return interruptible(f.cancel, [&] {
    RenderResult result = f.renderer.render(i);
    // The first frame rendered carries the accelerator's build in its stats; every frame
    // what re-aiming it cost.
    const double build_s = (f.build_reported ? 0 : f.renderer.build_s()) + f.renderer.last_aim_s();
    f.build_reported = true;
    return rendered(f.loaded, f.settings, f.renderer.accel(), build_s, std::move(result));
  });
}

// The film as a (height, width, channels) float32 array that keeps the render alive.
nb::ndarray<nb::numpy, const float, nb::ndim<3>> pixels(const std::shared_ptr<Rendered>& r) {
  const Film& film = r->result.film;
  auto* keep = new std::shared_ptr<Rendered>(r);
  nb::capsule owner(keep, [](void* p) noexcept { delete static_cast<std::shared_ptr<Rendered>*>(p); });
  const size_t shape[3] = {static_cast<size_t>(film.height()), static_cast<size_t>(film.width()),
                           static_cast<size_t>(film.channels())};
  return nb::ndarray<nb::numpy, const float, nb::ndim<3>>(film.data().data(), 3, shape, owner);
}

// PNG: through the OCIO config `config` (or $OCIO), opened once per config.
void write_png(const Rendered& r, const std::string& path, const std::string& config) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<DisplayEncoder>> encoders;
  const DisplayEncoder* display;
  {
    std::lock_guard<std::mutex> lock(mutex);
    std::unique_ptr<DisplayEncoder>& e = encoders[config];
    if (!e) e = std::make_unique<DisplayEncoder>(config);
    display = e.get();
  }
  const Film& film = r.result.film;
  nb::gil_scoped_release release;
  write_png_rgb8(path, film.width(), film.height(), display->encode(film));
}

// An image file's channels (EXR or PNG, through core/image_io): their names and a
// (height, width, channels) float32 array.
nb::tuple read_image_file(const std::string& path) {
  ImageData image;
  {
    nb::gil_scoped_release release;
    image = read_image(path, default_memory_limit());
  }
  auto* keep = new std::vector<float>(std::move(image.pixels));
  nb::capsule owner(keep, [](void* p) noexcept { delete static_cast<std::vector<float>*>(p); });
  const size_t shape[3] = {static_cast<size_t>(image.height), static_cast<size_t>(image.width),
                           image.channel_names.size()};
  return nb::make_tuple(image.channel_names,
                        nb::ndarray<nb::numpy, float, nb::ndim<3>>(keep->data(), 3, shape, owner));
}

nb::object value_object(const api::OptionValue& v) {
  return std::visit([](const auto& x) -> nb::object { return nb::cast(x); }, v);
}

// The table as Python sees it: one dict per entry.
nb::list option_table() {
  static const char* kScopes[] = {"render", "load", "cli"};
  static const char* kTypes[] = {"flag", "int", "float", "choice", "str", "list"};
  nb::list table;
  for (const api::OptionSpec& o : api::render_option_table()) {
    nb::dict d;
    d["name"] = o.name;
    d["flag"] = o.long_flag();
    d["group"] = o.group;
    d["scope"] = kScopes[static_cast<int>(o.scope)];
    d["type"] = kTypes[static_cast<int>(o.type)];
    d["default"] = value_object(o.default_value());
    d["help"] = o.help;
    d["choices"] = o.choices;
    if (o.type == api::OptionType::integer) {
      d["min"] = static_cast<long long>(o.min);
      d["max"] = static_cast<long long>(o.max);
    } else if (o.type == api::OptionType::real) {
      d["min"] = o.min;
      d["max"] = o.max;
    }
    table.append(d);
  }
  return table;
}

nb::dict camera_dict(const LoadedScene& s) {
  const CameraSpec& c = s.scene.camera;
  nb::dict d;
  d["from"] = std::vector<double>{c.from.x, c.from.y, c.from.z};
  d["at"] = std::vector<double>{c.at.x, c.at.y, c.at.z};
  d["up"] = std::vector<double>{c.up.x, c.up.y, c.up.z};
  d["fov_deg"] = c.fov_deg;
  d["resolution"] = std::vector<int>{c.width, c.height};
  return d;
}

Vec3 vec3(nb::handle v, const char* what) {
  const std::vector<double> x = nb::cast<std::vector<double>>(v);
  if (x.size() != 3) throw nb::value_error((std::string("camera ") + what + ": expected 3 numbers").c_str());
  return {x[0], x[1], x[2]};
}

void apply_camera_changes(CameraSpec& c, const nb::dict& d, bool resolution_allowed);

// Changes the camera: any of from, at, up, fov_deg, resolution; the rest stays.
void set_camera(LoadedScene& s, const nb::dict& d) { apply_camera_changes(s.scene.camera, d, true); }

// A frame's camera: the scene's with from, at, up or fov_deg changed (its resolution is
// the batch's).
CameraSpec camera_spec(const CameraSpec& base, const nb::dict& d) {
  CameraSpec c = base;
  apply_camera_changes(c, d, false);
  return c;
}

void apply_camera_changes(CameraSpec& c, const nb::dict& d, bool resolution_allowed) {
  for (auto [key, value] : d) {
    const std::string k = nb::cast<std::string>(key);
    if (k == "from") {
      c.from = vec3(value, "from");
    } else if (k == "at") {
      c.at = vec3(value, "at");
    } else if (k == "up") {
      c.up = vec3(value, "up");
    } else if (k == "fov_deg") {
      const double f = nb::cast<double>(value);
      if (!(f > 0 && f < 180)) throw nb::value_error("camera fov_deg: expected (0, 180)");
      c.fov_deg = f;
    } else if (k == "resolution" && resolution_allowed) {
      const std::vector<int> r = nb::cast<std::vector<int>>(value);
      if (r.size() != 2 || r[0] < 1 || r[1] < 1 || r[0] > kMaxImageSide || r[1] > kMaxImageSide)
        throw nb::value_error(
            ("camera resolution: expected [width, height], each 1.." + std::to_string(kMaxImageSide)).c_str());
      c.width = r[0];
      c.height = r[1];
    } else {
      throw nb::key_error(("camera has no '" + k + "' (from, at, up, fov_deg" +
                           (resolution_allowed ? ", resolution)" : "; a frame's resolution is its batch's)"))
                              .c_str());
    }
  }
}

nb::list list3(const Vec3& v) {
  nb::list l;
  l.append(v.x);
  l.append(v.y);
  l.append(v.z);
  return l;
}

nb::dict material_dict(const Material& m) {
  nb::dict d;
  d["color"] = list3(m.color);
  d["kd"] = m.kd;
  d["ks"] = m.ks;
  d["shine"] = m.shine;
  d["reflect"] = m.reflect;
  d["reflect_spread"] = m.reflect_spread;
  d["transmittance"] = m.transmittance;
  d["transmit_spread"] = m.transmit_spread;
  d["ior"] = m.ior;
  d["emission"] = list3(m.emission);
  if (m.checker) {
    nb::dict t;
    t["type"] = "checker";
    nb::list colors;
    colors.append(list3(m.checker->colors[0]));
    colors.append(list3(m.checker->colors[1]));
    t["colors"] = colors;
    t["size"] = m.checker->size;
    d["texture"] = t;
  }
  return d;
}

// A light as the JSON format gives it, of strength 1 times its colour (already scaled): a
// light that falls off by a power of 4 pi, which the loader divides by exactly 4 pi.
nb::dict light_dict(const Light& l) {
  nb::dict d;
  switch (l.type) {
    case LightType::point:
      d["type"] = "point";
      d["position"] = list3(l.position);
      if (l.falloff) d["power"] = 4.0 * M_PI;
      break;
    case LightType::directional:
      d["type"] = "directional";
      d["direction"] = list3(l.direction);
      break;
    case LightType::sphere:
      d["type"] = "sphere";
      d["position"] = list3(l.position);
      d["radius"] = l.radius;
      d["radiance"] = 1.0;
      d["visible"] = l.visible;
      break;
  }
  d["color"] = list3(l.color);
  d["shadows"] = l.casts_shadows;
  return d;
}

// A tessellated surface as the cylinder or cone it was made from, with its own facet count.
nb::dict surface_dict(const TessellatedSurface& s) {
  nb::dict d;
  const bool cylinder = s.base_radius == s.top_radius;
  d["type"] = cylinder ? "cylinder" : "cone";
  d["base"] = list3(s.base);
  d["apex"] = list3(s.top);
  if (cylinder) {
    d["radius"] = std::fabs(s.base_radius);
  } else {
    d["base_radius"] = std::fabs(s.base_radius);
    d["apex_radius"] = std::fabs(s.top_radius);
  }
  d["segments"] = s.segments;
  d["inside_visible"] = !s.outward;
  return d;
}

// The loaded scene in the JSON format (scenes/FORMAT.md), resolved: NFF, meshes, cylinders,
// params and -D already applied, each light's strength folded into its colour. Loading it
// gives the same scene, so the same pixels: the primitives of each family in their order
// (cylinders and cones as themselves, so that their facets keep their surface), only the
// materials a shape uses, in their order; the emitters of spherical lights come back from
// their lights.
nb::dict scene_dict(const LoadedScene& loaded) {
  const Scene& s = loaded.scene;
  std::vector<bool> is_emitter(s.spheres.size(), false);
  for (const Light& l : s.lights)
    if (l.emitter != UINT32_MAX) is_emitter[l.emitter] = true;
  std::vector<bool> used(s.materials.size(), false);
  for (size_t i = 0; i < s.spheres.size(); ++i)
    if (!is_emitter[i]) used[s.spheres[i].material] = true;
  for (const Polygon& p : s.polygons) used[p.material] = true;
  for (const Plane& p : s.planes) used[p.material] = true;

  nb::dict d;
  d["conetrace_scene"] = 1;
  const CameraSpec& c = s.camera;
  nb::dict cam;
  cam["from"] = list3(c.from);
  cam["at"] = list3(c.at);
  cam["up"] = list3(c.up);
  cam["fov_deg"] = c.fov_deg;
  cam["fov_convention"] = c.fov_convention == FovConvention::pixel_centers ? "pixel_centers" : "image_edges";
  nb::list res;
  res.append(c.width);
  res.append(c.height);
  cam["resolution"] = res;
  cam["hither"] = c.hither;
  d["camera"] = cam;
  if (!s.render_defaults.empty()) {
    nb::dict r;
    for (const SceneRenderDefault& v : s.render_defaults)
      std::visit([&](const auto& x) { r[v.name.c_str()] = x; }, v.value);
    d["render"] = r;
  }
  d["background"] = list3(s.background);
  if (s.ambient.x != 0 || s.ambient.y != 0 || s.ambient.z != 0) {
    nb::dict a;
    a["color"] = list3(s.ambient);
    d["ambient"] = a;
  }
  nb::dict materials;
  for (size_t i = 0; i < s.materials.size(); ++i) {
    if (!used[i]) continue;
    if (materials.contains(s.materials[i].name.c_str()))
      throw nb::value_error(("two materials are named '" + s.materials[i].name + "'").c_str());
    materials[s.materials[i].name.c_str()] = material_dict(s.materials[i]);
  }
  d["materials"] = materials;
  nb::list lights;
  for (const Light& l : s.lights) lights.append(light_dict(l));
  d["lights"] = lights;

  nb::list shapes;
  auto material_name = [&](uint32_t m) { return nb::str(s.materials[m].name.c_str()); };
  for (size_t i = 0; i < s.spheres.size(); ++i) {
    if (is_emitter[i]) continue;
    const Sphere& sp = s.spheres[i];
    nb::dict o;
    o["type"] = "sphere";
    o["center"] = list3(sp.center);
    o["radius"] = sp.radius;
    o["inside_visible"] = sp.inside_visible;
    o["material"] = material_name(sp.material);
    shapes.append(o);
  }
  uint32_t last_surface = kNoSurface;
  for (const Polygon& p : s.polygons) {
    if (p.surface != kNoSurface) {
      if (p.surface == last_surface) continue;  // one of the facets already written
      last_surface = p.surface;
      nb::dict o = surface_dict(s.surfaces[p.surface]);
      o["material"] = material_name(p.material);
      shapes.append(o);
      continue;
    }
    nb::dict o;
    o["type"] = "polygon";
    nb::list vs;
    for (uint32_t k = 0; k < p.count; ++k) vs.append(list3(s.vertices[p.first + k]));
    o["vertices"] = vs;
    if (p.has_vertex_normals) {
      nb::list ns;
      for (uint32_t k = 0; k < p.count; ++k) ns.append(list3(s.normals[p.first + k]));
      o["normals"] = ns;
    }
    o["material"] = material_name(p.material);
    shapes.append(o);
  }
  for (const Plane& p : s.planes) {
    nb::dict o;
    o["type"] = "plane";
    o["point"] = list3(p.point);
    o["normal"] = list3(p.normal);
    o["material"] = material_name(p.material);
    shapes.append(o);
  }
  d["shapes"] = shapes;
  return d;
}

}  // namespace

}  // namespace ct::py

NB_MODULE(_conetrace, m) {
  using namespace ct::py;
  m.doc() = "conetrace's C++ core: scenes, renders, images (use the conetrace package, not this module)";
  nb::exception<ct::SceneError>(m, "SceneError", PyExc_ValueError);
  nb::exception<ct::api::UsageError>(m, "UsageError", PyExc_ValueError);

  nb::class_<LoadedScene>(m, "LoadedScene")
      .def_prop_ro("name", [](const LoadedScene& s) { return s.name; })
      .def_prop_ro("load_s", [](const LoadedScene& s) { return s.load_s; })
      .def_prop_ro("warnings", [](const LoadedScene& s) { return s.scene.warnings; })
      .def_prop_ro(
          "counts",
          [](const LoadedScene& s) {
    return std::map<std::string, size_t>{{"spheres", s.scene.spheres.size()},
                                         {"polygons", s.scene.polygons.size()},
                                         {"planes", s.scene.planes.size()},
                                         {"lights", s.scene.lights.size()}};
          })
      .def("camera", &camera_dict)
      .def("to_dict", &scene_dict)
      .def("set_camera", &set_camera, "changes"_a);

  nb::class_<Rendered>(m, "Rendered")
      .def_prop_ro("width", [](const Rendered& r) { return r.result.film.width(); })
      .def_prop_ro("height", [](const Rendered& r) { return r.result.film.height(); })
      .def_prop_ro("channels", [](const Rendered& r) { return r.result.film.channel_names(); })
      .def_prop_ro("stats_json", [](const Rendered& r) { return r.stats_json; })
      .def(
          "write_exr",
          [](const Rendered& r, const std::string& path) {
    nb::gil_scoped_release release;
    ct::write_exr(path, r.result.film);
          })
      .def("write_png", &write_png, "path"_a, "config"_a);

  nb::class_<Frames>(m, "Frames")
      .def_prop_ro("count", [](const Frames& f) { return f.renderer.frames(); })
      .def_prop_ro("build_s", [](const Frames& f) { return f.renderer.build_s(); })
      .def_prop_ro("aims", [](const Frames& f) { return f.renderer.aims(); })
      .def("render", &render_frame, "index"_a);

  m.def("option_table", &option_table);
  m.def("frames", &frames, "scene"_a, "options"_a, "cameras"_a, nb::keep_alive<0, 1>());
  m.def("set_exr_threads", [](int n) {
    if (n < 0) throw nb::value_error("set_exr_threads: expected 0 (none) or more threads");
    ct::set_exr_threads(n);
  });
  m.def("exr_threads", &ct::exr_threads);
  m.def("load_file", &load_file, "path"_a, "defines"_a, "options"_a);
  m.def("load_text", &load_text, "text"_a, "name"_a, "defines"_a, "options"_a);
  m.def("render", &render, "scene"_a, "options"_a);
  m.def("pixels", &pixels, "rendered"_a);
  m.def("read_image", &read_image_file, "path"_a);
}
