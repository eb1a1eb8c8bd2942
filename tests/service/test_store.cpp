// The coordinator's SQLite store: its errors name the database file (StoreError), and a
// store that cannot be opened throws instead of leaving a half-built object. No DDS.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ragmop/coordinator/store.hpp"

using ragmop::coordinator::Store;
using ragmop::coordinator::StoreError;

namespace {

std::filesystem::path scratch(const std::string& name) {
    auto p = std::filesystem::path(RAGMOP_BINARY_DIR) / "service-test-scratch" / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

}  // namespace

TEST(Store, OpenFailureIsAStoreErrorNamingThePath) {
    // A database inside a folder that does not exist: sqlite3_open returns
    // SQLITE_CANTOPEN (and a handle that must still be closed).
    const std::string path = (scratch("store-open") / "missing-folder" / "store.db").string();
    try {
        Store store(path);
        FAIL() << "opened " << path;
    } catch (const StoreError& e) {
        EXPECT_EQ(e.path(), path);
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
}

TEST(Store, CasesRoundTripAndReopen) {
    const std::string path = (scratch("store-roundtrip") / "store.db").string();
    std::string id;
    {
        Store store(path);
        id = store.add_case("demo case", "hash", "{}", "client", "request-1");
        EXPECT_EQ(store.find_request("client", "request-1"), id);
    }
    Store reopened(path);  // the tables exist: the schema statements are idempotent
    const auto cases = reopened.cases();
    ASSERT_EQ(cases.size(), 1u);
    EXPECT_EQ(cases[0].case_id, id);
    EXPECT_EQ(cases[0].name, "demo case");
    EXPECT_EQ(cases[0].state, "queued");
}
