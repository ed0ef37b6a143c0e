#pragma once
// Shared helpers for the test suites: where test data and third-party fixtures
// live, a substring test, and an expect-throws that checks the message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace rsc::test {

// tests/data in the source tree.
inline std::filesystem::path dataDir() { return RSC_TEST_DATA_DIR; }

// scenes/ in the source tree.
inline std::filesystem::path scenesDir() { return RSC_SCENES_DIR; }

// ../shared/fixtures (or $RSC_FIXTURES_DIR), or nullopt when absent.
inline std::optional<std::filesystem::path> fixturesDir() {
  if (const char* env = std::getenv("RSC_FIXTURES_DIR")) {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
  }
  std::filesystem::path p = RSC_FIXTURES_DIR;
  if (std::filesystem::is_directory(p)) return std::filesystem::weakly_canonical(p);
  return std::nullopt;
}

// A fresh, empty temporary directory for one test.
inline std::filesystem::path tempDir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() /
           ("rsc_test_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// Whether `part` occurs in `text` (messages, program output, files).
inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace rsc::test

namespace rsc {
using test::contains;
}  // namespace rsc

// Skips the current test, with a message, when ../shared/fixtures is absent.
#define RSC_REQUIRE_FIXTURES(var)                                           \
  const auto var##_opt = ::rsc::test::fixturesDir();                        \
  if (!var##_opt) GTEST_SKIP() << "../shared/fixtures is absent; skipping"; \
  const std::filesystem::path var = *var##_opt

// Expects `stmt` to throw `ExceptionType` whose what() contains `substring`.
#define EXPECT_THROW_MSG(stmt, ExceptionType, substring)                                   \
  do {                                                                                     \
    try {                                                                                  \
      stmt;                                                                                \
      ADD_FAILURE() << "expected " #ExceptionType " containing \"" << (substring)          \
                    << "\", nothing was thrown";                                           \
    } catch (const ExceptionType& e) {                                                     \
      EXPECT_NE(std::string(e.what()).find(substring), std::string::npos)                  \
          << "message was: " << e.what() << "\nexpected to contain: " << (substring);      \
    } catch (const std::exception& e) {                                                    \
      ADD_FAILURE() << "expected " #ExceptionType ", got another exception: " << e.what(); \
    }                                                                                      \
  } while (0)
