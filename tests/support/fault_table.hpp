#pragma once
// One row of the README's fault table (issue 7, "What must hold"): a test that
// tries a fault, a bad input or an attack declares what it tried and what the
// user sees; when the test ends the row is written with the verdict, or with
// "FAILED" if any assertion failed, to PLATOON_FAULT_TABLE_DIR/<test>.json.
// scripts/fault-table.sh renders the rows; a test checks the README has them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace platoon::test {

class FaultRow {
 public:
  // verdict: what holds when the test passes ("survived", "refused",
  // "nothing lost"). Texts must not depend on timing: the README compares them.
  FaultRow(std::string fault, std::string tried, std::string outcome, std::string verdict)
      : fault_(std::move(fault)),
        tried_(std::move(tried)),
        outcome_(std::move(outcome)),
        verdict_(std::move(verdict)) {}
  ~FaultRow() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    if (info == nullptr) return;
    const std::string test = std::string(info->test_suite_name()) + "." + info->name();
    nlohmann::ordered_json row;
    row["test"] = test;
    row["fault"] = fault_;
    row["tried"] = tried_;
    row["outcome"] = outcome_;
    row["verdict"] = ::testing::Test::HasFailure() ? "FAILED" : verdict_;
    std::error_code ec;
    const std::filesystem::path dir = PLATOON_FAULT_TABLE_DIR;
    std::filesystem::create_directories(dir, ec);
    std::string file = test;
    for (char& c : file) {
      if (c == '/') c = '_';
    }
    std::ofstream(dir / (file + ".json")) << row.dump() << "\n";
  }
  FaultRow(const FaultRow&) = delete;
  FaultRow& operator=(const FaultRow&) = delete;

 private:
  std::string fault_, tried_, outcome_, verdict_;
};

}  // namespace platoon::test
