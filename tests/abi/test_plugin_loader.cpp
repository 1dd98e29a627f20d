// PluginLoader against one fixture per failure mode: exact status and exact message (path substituted), so a
// changed message fails here and is changed on purpose.
#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "plugin_loader.hpp"

namespace usph::host {
// Readable gtest failures for the status enum.
void PrintTo(LoadStatus s, std::ostream* os) { *os << to_string(s); }
}  // namespace usph::host

namespace {

namespace fs = std::filesystem;
using usph::host::Candidate;
using usph::host::LoadResult;
using usph::host::LoadStatus;
using usph::host::PluginLoader;

std::string fixture(const std::string& name) { return (fs::path(USPH_FIXTURE_DIR) / name).string(); }

const std::string host_abi = std::to_string(USPH_ABI_MAJOR) + "." + std::to_string(USPH_ABI_MINOR);

TEST(PluginLoaderRefuses, PlainSharedLibraryAsNotAPlugin) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_plain.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_EQ(r.message, f + ": not a usph plugin (no usph_v1 section); build it with usph_add_behavior() and "
                           "USPH_PLUGIN_ENTRY()");
}

TEST(PluginLoaderRefuses, TextFileAsNotASharedLibrary) {
  PluginLoader loader;
  const std::string f = fixture("garbage.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_EQ(r.message, f + ": not a shared library (not ELF, empty or truncated)");
}

TEST(PluginLoaderRefuses, EmptyFileAsNotASharedLibrary) {
  PluginLoader loader;
  const std::string f = fixture("empty.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_EQ(r.message, f + ": not a shared library (not ELF, empty or truncated)");
}

// Found by tests/fuzz/fuzz_plugin_screen: a header whose section table lies past the end of the file made
// boost::dll read through a null pointer; the structural check refuses it first.
TEST(PluginLoaderRefuses, ElfWithItsSectionTablePastTheEndAsDamaged) {
  const std::string f = std::string(USPH_SOURCE_DIR) + "/tests/fuzz/regressions/plugin_boost_section_table_past_end.so";
  Candidate c;
  const LoadResult r = PluginLoader::screen(f, c);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_EQ(r.message, f + ": not a shared library (an ELF file for another kind of machine (not 64-bit little-endian))");
}

TEST(PluginLoaderRefuses, TruncatedPluginAsDamaged) {
  // The first half of a real plugin: its section table (at the end of the file) is cut off.
  const fs::path whole = fs::path(USPH_PLUGIN_DIR) / "gravity.so";
  const fs::path half = fs::temp_directory_path() / ("usph-truncated-" + std::to_string(::getpid()) + ".so");
  fs::copy_file(whole, half, fs::copy_options::overwrite_existing);
  fs::resize_file(half, fs::file_size(whole) / 2);
  Candidate c;
  const LoadResult r = PluginLoader::screen(half, c);
  fs::remove(half);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_EQ(r.message, half.string() + ": not a shared library (a damaged ELF file (its section table lies outside the file))");
}

TEST(PluginLoaderRefuses, SectionWithoutEntryAsMissingEntry) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_missing_entry.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::missing_entry);
  EXPECT_EQ(r.message,
            f + ": has a usph_v1 section but no 'usph_plugin_entry' entry; add USPH_PLUGIN_ENTRY(your_entry_function)");
}

TEST(PluginLoaderRefuses, OtherAbiMajorAsMajorMismatch) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_abi_major2.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::abi_major_mismatch);
  EXPECT_EQ(r.message, f + ": library was built against usph ABI 2." + std::to_string(USPH_ABI_MINOR) +
                           ", but this host speaks ABI " + host_abi + ": rebuild the plugin against usph SDK " +
                           std::to_string(USPH_ABI_MAJOR) + ".x");
  EXPECT_EQ(loader.find("abi_major2"), nullptr);
}

TEST(PluginLoaderRefuses, FloatBuildAsMajorMismatch) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_real_size4.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::abi_major_mismatch);
  EXPECT_EQ(r.message, f + ": built with 4-byte reals, but this host uses 8-byte reals (usph_real = double in ABI "
                           "1): rebuild it against SDK " + host_abi);
  EXPECT_EQ(loader.find("abi_float"), nullptr);
}

TEST(PluginLoaderRefuses, NewerAbiMinorAsMinorNewer) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_newer_minor.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::abi_minor_newer);
  EXPECT_EQ(r.message, f + ": library was built against usph ABI " + std::to_string(USPH_ABI_MAJOR) + "." +
                           std::to_string(USPH_ABI_MINOR + 1) + ", newer than this host's ABI " + host_abi +
                           ": upgrade usph, or rebuild the plugin against SDK " + host_abi);
  EXPECT_EQ(loader.find("abi_newer"), nullptr);
}

TEST(PluginLoaderRefuses, OversizedBehaviorDescriptorAsStructOversized) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_oversized_behavior.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::struct_oversized);
  EXPECT_EQ(r.message, f + ": behavior 0 'abi_oversized' descriptor is " +
                           std::to_string(sizeof(usph_behavior_desc) + 64) + " bytes, larger than the " +
                           std::to_string(sizeof(usph_behavior_desc)) + " bytes of ABI " + host_abi +
                           " (which it claims, built " + host_abi +
                           "): the plugin is corrupt or was built against a modified SDK; rebuild it against SDK " +
                           host_abi);
  EXPECT_EQ(loader.find("abi_oversized"), nullptr);
}

TEST(PluginLoaderRefuses, OversizedLibraryDescriptorAsStructOversized) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_oversized_library.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::struct_oversized);
  EXPECT_EQ(r.message, f + ": library descriptor is " + std::to_string(sizeof(usph_library_desc) + 64) +
                           " bytes, larger than the " + std::to_string(sizeof(usph_library_desc)) + " bytes of ABI " +
                           host_abi + " (which it claims, built " + host_abi +
                           "): the plugin is corrupt or was built against a modified SDK; rebuild it against SDK " +
                           host_abi);
  EXPECT_EQ(loader.find("abi_big_library"), nullptr);
}

TEST(PluginLoaderRefuses, PassWithoutKernelAsInvalidDescriptor) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_null_kernel.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::invalid_descriptor);
  EXPECT_EQ(r.message, f + ": behavior 0 'abi_null_kernel': pass 'broken' has no kernel");
  EXPECT_EQ(loader.find("abi_null_kernel"), nullptr);
}

TEST(PluginLoaderRefuses, ChannelOnRequestWithoutItsCallbackAsInvalidDescriptor) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_on_request_unasked.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::invalid_descriptor);
  EXPECT_EQ(r.message, f + ": behavior 0 'abi_on_request_unasked': channel 'abi_warm_start' is USPH_CHANNEL_ON_REQUEST "
                           "but channel_requests is NULL: set it (usph::sdk::channel_requests<&fn>) or drop the flag");
  EXPECT_EQ(loader.find("abi_on_request_unasked"), nullptr);
}

TEST(PluginLoaderRefuses, UnknownChannelFlagAsInvalidDescriptorNamingTheKnownOnes) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_channel_flag_unknown.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::invalid_descriptor);
  EXPECT_EQ(r.message, f + ": behavior 0 'abi_channel_flag_unknown': channel 'abi_odd' has unknown flags 16 (ABI " +
                           host_abi + " knows USPH_CHANNEL_PERSISTENT = 1, USPH_CHANNEL_RAGGED = 2, "
                           "USPH_CHANNEL_NO_OUTPUT = 4, USPH_CHANNEL_ON_REQUEST = 8)");
}

// A behavior built as ABI 1.6 could not mean bit 8 as USPH_CHANNEL_ON_REQUEST: the loader clears it (the channel is
// then always allocated, as a 1.6 host did), where a 1.7 behavior keeps it.
TEST(PluginLoaderLoads, OnRequestFlagOnlyFromAbi17Behaviors) {
  PluginLoader loader;
  const LoadResult r = loader.load(fixture("abi_fx_on_request.so"));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(loader.find("abi_on_request_1_6")->channels[0].flags, USPH_CHANNEL_PERSISTENT);
  EXPECT_EQ(loader.find("abi_on_request")->channels[0].flags, USPH_CHANNEL_PERSISTENT | USPH_CHANNEL_ON_REQUEST);
}

TEST(PluginLoaderRefuses, UnadvertisedIdAsInvalidDescriptor) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_unadvertised.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::invalid_descriptor);
  EXPECT_EQ(r.message, f + ": behavior 0 'abi_unadvertised': id 'abi_unadvertised' is not advertised; add "
                           "USPH_ADVERTISE_BEHAVIOR(entry, abi_unadvertised)");
  EXPECT_EQ(loader.find("abi_unadvertised"), nullptr);
  EXPECT_EQ(loader.find("abi_other"), nullptr);
}

TEST(PluginLoaderRefuses, SecondFileWithSameIdAsDuplicateNamingBothFiles) {
  PluginLoader loader;
  const std::string a = fixture("abi_fx_dup_a.so"), b = fixture("abi_fx_dup_b.so");
  ASSERT_TRUE(loader.load(a).ok());
  const LoadResult r = loader.load(b);
  EXPECT_EQ(r.status, LoadStatus::duplicate_id);
  EXPECT_EQ(r.message, b + ": behavior id 'dup_behavior' (version 2.0.0) is already provided by " + a +
                           " (version 1.0.0); remove one of the two files from the plugin path");
  // The first file keeps the id.
  const auto* kept = loader.find("dup_behavior");
  ASSERT_NE(kept, nullptr);
  EXPECT_EQ(kept->file, fs::path(a));
  EXPECT_STREQ(kept->desc.version, "1.0.0");
}

TEST(PluginLoaderRefuses, LibraryWhoseInitFailsAsInitFailedWithItsReason) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_init_failed.so");
  const LoadResult r = loader.load(f);
  EXPECT_EQ(r.status, LoadStatus::init_failed);
  EXPECT_EQ(r.message, f + ": library 'abi-init-fails' (behaviors abi_init_fails) failed to initialise (status 1): "
                           "license file /nonexistent/abi.lic not found");
  EXPECT_EQ(loader.find("abi_init_fails"), nullptr);
  // A refused file is not remembered as loaded: asking again fails the same way.
  EXPECT_EQ(loader.load(f).status, LoadStatus::init_failed);
}

TEST(PluginLoaderLoads, GoodPluginOnceAndKeepsHostSizedTables) {
  PluginLoader loader;
  const std::string f = fixture("abi_fx_good.so");
  const LoadResult r = loader.load(f);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.message, "");
  EXPECT_TRUE(loader.load(f).ok());  // idempotent per file
  const auto* b = loader.find("abi_good");
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->file, fs::path(f));
  EXPECT_EQ(b->library_name, "abi-good");
  EXPECT_EQ(b->desc.struct_size, sizeof(usph_behavior_desc));
  EXPECT_EQ(b->desc.pass_count, 3u);
  EXPECT_EQ(b->desc.passes, b->passes.data());
  EXPECT_EQ(b->desc.channels, b->channels.data());
  EXPECT_EQ(loader.behaviors().size(), 1u);
}

// A plugin built against SDK 1.0 (minor 0, property entries without 1.1's unit_2d) loads: the host copies each
// entry's struct_size bytes at the plugin's stride and zero-fills the rest, ignoring what lies past a 1.0 entry.
TEST(PluginLoaderLoads, Abi10PluginWithShorterPropertyEntries) {
  PluginLoader loader;
  const LoadResult r = loader.load(fixture("abi_fx_abi_1_0.so"));
  ASSERT_TRUE(r.ok()) << r.message;
  const auto* b = loader.find("abi_v1_0");
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->properties.size(), 2u);
  EXPECT_EQ(std::string(b->properties[0].name), "push");
  EXPECT_EQ(std::string(b->properties[1].name), "unused");
  for (const auto& p : b->properties) {
    EXPECT_EQ(p.struct_size, sizeof(usph_property_desc));
    EXPECT_EQ(p.unit_2d, nullptr);
  }
  EXPECT_EQ(b->properties[0].default_value[0], 1.0);
}

TEST(PluginLoaderScreen, ListsAdvertisedIdsWithoutLoadingTheFile) {
  const std::string f = fixture("abi_fx_screen.so");
  Candidate c;
  const LoadResult r = PluginLoader::screen(f, c);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(c.file, fs::path(f));
  EXPECT_EQ(c.advertised_ids, (std::vector<std::string>{"abi_screen_a", "abi_screen_b"}));
  // RTLD_NOLOAD only finds a library already mapped into the process; no test here loads this one.
  void* handle = dlopen(f.c_str(), RTLD_NOW | RTLD_NOLOAD);
  EXPECT_EQ(handle, nullptr) << "screen() dlopened " << f;
  if (handle) dlclose(handle);
}

TEST(PluginLoaderDiscover, PutsNonPluginsIntoSkippedAndPluginsIntoCandidates) {
  PluginLoader loader;
  loader.add_search_dir(USPH_FIXTURE_DIR);
  std::vector<std::string> skipped;
  const std::vector<Candidate> found = loader.discover(&skipped);
  // Sorted by file name within the folder.
  EXPECT_EQ(skipped, (std::vector<std::string>{
                         fixture("abi_fx_missing_entry.so") +
                             ": has a usph_v1 section but no 'usph_plugin_entry' entry; add "
                             "USPH_PLUGIN_ENTRY(your_entry_function)",
                         fixture("abi_fx_plain.so") + ": not a usph plugin (no usph_v1 section); build it with "
                                                      "usph_add_behavior() and USPH_PLUGIN_ENTRY()",
                         fixture("empty.so") + ": not a shared library (not ELF, empty or truncated)",
                         fixture("garbage.so") + ": not a shared library (not ELF, empty or truncated)",
                     }));
  std::vector<std::string> files;
  for (const auto& c : found) files.push_back(c.file.filename().string());
  EXPECT_EQ(files, (std::vector<std::string>{
                       "abi_fx_abi_1_0.so", "abi_fx_abi_major2.so", "abi_fx_bad_default.so",
                       "abi_fx_builtin_channel.so", "abi_fx_channel_flag_unknown.so", "abi_fx_create_fails.so",
                       "abi_fx_dup_a.so", "abi_fx_dup_b.so", "abi_fx_good.so", "abi_fx_init_failed.so", "abi_fx_nan.so",
                       "abi_fx_newer_minor.so", "abi_fx_null_kernel.so", "abi_fx_on_request.so",
                       "abi_fx_on_request_unasked.so", "abi_fx_oversized_behavior.so", "abi_fx_oversized_library.so",
                       "abi_fx_real_size4.so", "abi_fx_scatter.so", "abi_fx_screen.so", "abi_fx_shape_a.so", "abi_fx_shape_b.so",
                       "abi_fx_throws.so", "abi_fx_unadvertised.so"}));
  // Discovery only screens: nothing is registered.
  EXPECT_TRUE(loader.behaviors().empty());
}

TEST(PluginLoaderLoadBehavior, UnknownIdSuggestsTheClosestAdvertisedOne) {
  PluginLoader loader;
  loader.add_search_dir(USPH_FIXTURE_DIR);
  const std::vector<Candidate> found = loader.discover();
  const LoadResult r = loader.load_behavior("abi_god", found);
  EXPECT_EQ(r.status, LoadStatus::not_a_plugin);
  EXPECT_NE(r.message.find("no plugin provides behavior 'abi_god'; did you mean 'abi_good'?"), std::string::npos)
      << r.message;
  EXPECT_EQ(loader.find("abi_good"), nullptr);
}

TEST(PluginLoaderLoadBehavior, LoadsOnlyTheFileAdvertisingTheId) {
  PluginLoader loader;
  loader.add_search_dir(USPH_FIXTURE_DIR);
  const LoadResult r = loader.load_behavior("abi_throw", loader.discover());
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_NE(loader.find("abi_throw"), nullptr);
  EXPECT_EQ(loader.behaviors().size(), 1u);
}

}  // namespace
