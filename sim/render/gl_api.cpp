#include "sim/render/gl_api.h"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <vector>

namespace ofn::render::gl {
namespace {

core::Status load_once() {
  std::vector<std::string> names;
  if (const char* env = std::getenv("OFN_OSMESA_LIBRARY"); env && *env)
    names.emplace_back(env);
  else
    names = {"libOSMesa.so.8", "libOSMesa.so"};
  void* handle = nullptr;
  std::string tried;
  for (const auto& n : names) {
    handle = ::dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle) break;
    const char* e = ::dlerror();
    tried += (tried.empty() ? "" : "; ") + std::string(e ? e : n);
  }
  if (!handle) {
    return core::failure(
        "cannot load libOSMesa (" + tried +
        "); install Debian's libosmesa6, or set OFN_OSMESA_LIBRARY to the library's path");
  }
  // Never dlclose()d: the table stays valid for the life of the process.
  Api& a = detail::table();
  std::string missing;
  auto* get_proc =
      reinterpret_cast<OSMESAproc (*)(const char*)>(::dlsym(handle, "OSMesaGetProcAddress"));
  auto resolve = [&](const char* name) -> void* {
    void* p = ::dlsym(handle, name);
    if (!p && get_proc) p = reinterpret_cast<void*>(get_proc(name));
    if (!p) missing += (missing.empty() ? "" : ", ") + std::string(name);
    return p;
  };
#define OFN_GL_RESOLVE(f) a.f = reinterpret_cast<decltype(a.f)>(resolve(#f));
  OFN_GL_FUNCTIONS(OFN_GL_RESOLVE)
#undef OFN_GL_RESOLVE
  if (!missing.empty())
    return core::failure("libOSMesa lacks " + missing + " (a Mesa with GL 3.3 core is needed)");
  return {};
}

}  // namespace

core::Status load() {
  static const core::Status result = load_once();
  return result;
}

}  // namespace ofn::render::gl
