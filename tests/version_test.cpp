#include <gtest/gtest.h>

#include <saltus/version.hpp>
#include <string_view>

#ifndef SALTUS_EXPECTED_VERSION
#error "SALTUS_EXPECTED_VERSION must be defined by the build system"
#endif

TEST(Version, LibraryMatchesProjectVersion) {
  EXPECT_EQ(std::string_view(saltus::version_string()), std::string_view(SALTUS_EXPECTED_VERSION));
}

TEST(Version, HeaderMatchesProjectVersion) {
  EXPECT_EQ(std::string_view(saltus::kVersionString), std::string_view(SALTUS_EXPECTED_VERSION));
  EXPECT_EQ(std::string_view(SALTUS_VERSION_STRING), std::string_view(SALTUS_EXPECTED_VERSION));
}
