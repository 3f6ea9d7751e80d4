#include "plugin_host/plugin_library.h"

#include <dlfcn.h>
#include <link.h>

#include <cstring>
#include <utility>

#include <boost/dll/shared_library.hpp>
#include <boost/dll/shared_library_load_mode.hpp>

#include "plugin_host/plugin_descriptor_check.h"
#include "plugin_host/plugin_error.h"
#include "vilog/plugin_descriptor.h"
#include "vilog/register_plugin.h"

namespace vilog::kernel {
namespace {

constexpr const char* kDescriptorSymbol = "vilog_plugin_descriptor";
constexpr const char* kFactoryAlias = "vilog_create_plugin";

// What the dynamic linker knows of an exported symbol: whether it is defined in the library
// itself (dlsym on a handle also searches the library's dependencies) and its size.
struct SymbolFacts {
  bool known = false;  // dladdr1 could tell
  bool in_library = true;
  std::size_t size = 0;
};

SymbolFacts symbolFacts(void* handle, const void* address) {
  SymbolFacts facts;
  Dl_info info{};
  void* symbol_entry = nullptr;
  struct link_map* map = nullptr;
  if (dladdr1(address, &info, &symbol_entry, RTLD_DL_SYMENT) == 0 ||
      dlinfo(handle, RTLD_DI_LINKMAP, &map) != 0 || map == nullptr) {
    return facts;
  }
  facts.known = true;
  facts.in_library = info.dli_fname != nullptr && map->l_name != nullptr &&
                     std::strcmp(info.dli_fname, map->l_name) == 0;
  const auto* symbol = static_cast<const ElfW(Sym)*>(symbol_entry);
  facts.size = symbol != nullptr ? static_cast<std::size_t>(symbol->st_size) : 0;
  return facts;
}

// The dynamic linker's own words from boost's message ("boost::dll::shared_library::load()
// failed (dlerror system message: <file>: <text>): Bad file descriptor"), without the file.
std::string loadFailure(const std::string& boost_message, const std::string& file) {
  const std::string marker = "dlerror system message: ";
  const std::size_t begin = boost_message.find(marker);
  const std::size_t end = boost_message.rfind("): ");
  if (begin == std::string::npos || end == std::string::npos || end < begin) return boost_message;
  std::string text = boost_message.substr(begin + marker.size(), end - begin - marker.size());
  if (text.compare(0, file.size() + 2, file + ": ") == 0) text.erase(0, file.size() + 2);
  return text;
}

std::string orEmpty(const char* text) { return text != nullptr ? std::string(text) : std::string(); }

// Deletes a plugin's object with the plugin's own (virtual) destructor, then lets go of the
// library: the last object gone is what unloads it. Runs in kernel code (the shared_ptr's
// control block is the kernel's), so nothing of the plugin is needed after the delete.
struct LibraryBoundDeleter {
  std::shared_ptr<boost::dll::shared_library> library;
  void operator()(Plugin* object) noexcept {
    delete object;
    library.reset();
  }
};

}  // namespace

PluginLibrary::PluginLibrary(std::shared_ptr<boost::dll::shared_library> library, PluginInfo info)
    : library_(std::move(library)), info_(std::move(info)) {}

PluginLibrary PluginLibrary::open(const std::filesystem::path& file) {
  const std::string file_name = file.string();
  namespace mode = boost::dll::load_mode;
  auto library = std::make_shared<boost::dll::shared_library>();
  try {
    library->load(boost::dll::fs::path(file_name), mode::rtld_now | mode::rtld_local);
  } catch (const std::exception& e) {
    // boost's message carries dlerror(): "invalid ELF header", "undefined symbol: ...".
    throw PluginError(file_name,
                      "cannot be loaded as a shared library: " + loadFailure(e.what(), file_name));
  }

  if (!library->has(kDescriptorSymbol)) {
    throw PluginError(file_name,
                      "exports no 'vilog_plugin_descriptor' ABI record: not a vilog plugin (a "
                      "plugin registers itself with VILOG_REGISTER_PLUGIN)");
  }
  const VilogPluginDescriptor& descriptor = library->get<const VilogPluginDescriptor>(kDescriptorSymbol);
  const SymbolFacts facts = symbolFacts(library->native(), &descriptor);
  if (facts.known && !facts.in_library) {
    throw PluginError(file_name,
                      "defines no 'vilog_plugin_descriptor' ABI record of its own (the symbol "
                      "comes from a library it depends on): not a vilog plugin");
  }
  if (const auto problem = descriptorProblem(descriptor, facts.known ? facts.size : 0)) {
    throw PluginError(file_name, "refused: " + *problem);
  }
  if (!library->has(kFactoryAlias)) {
    throw PluginError(file_name,
                      "has an ABI record but exports no factory 'vilog_create_plugin' (a plugin "
                      "registers itself with VILOG_REGISTER_PLUGIN)");
  }

  PluginInfo info;
  info.name = descriptor.name;
  info.kind = static_cast<PluginKind>(descriptor.kind);
  info.version = orEmpty(descriptor.version);
  info.summary = orEmpty(descriptor.summary);
  info.sdk_version = orEmpty(descriptor.sdk_version);
  info.file = file;
  return PluginLibrary(std::move(library), std::move(info));
}

std::shared_ptr<Plugin> PluginLibrary::createInstance() const {
  const std::string file_name = info_.file.string();
  auto& factory = library_->get_alias<detail::PluginFactory>(kFactoryAlias);
  std::unique_ptr<Plugin> object;
  try {
    object = factory();
  } catch (const std::exception& e) {
    throw PluginError(file_name,
                      "the factory of plugin '" + info_.name + "' threw: " + std::string(e.what()));
  } catch (...) {
    throw PluginError(file_name, "the factory of plugin '" + info_.name +
                                     "' threw an exception that is not a std::exception");
  }
  if (!object) {
    throw PluginError(file_name, "the factory of plugin '" + info_.name + "' returned no object");
  }
  // If the shared_ptr cannot be made (bad_alloc) it calls the deleter on the object itself.
  return std::shared_ptr<Plugin>(object.release(), LibraryBoundDeleter{library_});
}

}  // namespace vilog::kernel
