// wheelset cache: where the contact-table cache is, and clearing it (io/table_cache.hpp; docs/cli.md).
#include <fmt/format.h>

#include "commands.hpp"
#include "wheelset/io/table_cache.hpp"

namespace wheelset::cli {

void register_cache(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("cache", "The contact-table cache: its directory, or clear it");
  cmd->require_subcommand(1);
  cmd->add_subcommand("path", "Print the cache directory (or that the cache is disabled)")->callback([] {
    const io::TableCache c = io::TableCache::from_environment();
    if (c.enabled())
      fmt::print("{}\n", c.dir().string());
    else
      fmt::print("disabled (WHEELSET_CACHE=off, or no WHEELSET_CACHE_DIR, XDG_CACHE_HOME or HOME)\n");
  });
  cmd->add_subcommand("clear", "Remove every cached contact table")->callback([] {
    const io::TableCache c = io::TableCache::from_environment();
    const std::size_t n = c.clear();
    fmt::print("removed {} file{} from {}\n", n, n == 1 ? "" : "s", c.enabled() ? c.dir().string() : "(disabled)");
  });
}

}  // namespace wheelset::cli
