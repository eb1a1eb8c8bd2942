#include "ragmop/coordinator/store_check.hpp"

#include <sqlite3.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ragmop::coordinator {

namespace {

struct Db {
    sqlite3* db = nullptr;
    ~Db() { sqlite3_close(db); }
};

struct Stmt {
    sqlite3_stmt* s = nullptr;
    ~Stmt() { sqlite3_finalize(s); }
};

// Every first column of the rows of sql; false (and *error) when it cannot be run.
bool rows(sqlite3* db, const char* sql, std::vector<std::string>& out, std::string* error) {
    Stmt st;
    if (sqlite3_prepare_v2(db, sql, -1, &st.s, nullptr) != SQLITE_OK) {
        if (error) *error = sqlite3_errmsg(db);
        return false;
    }
    for (;;) {
        const int rc = sqlite3_step(st.s);
        if (rc == SQLITE_DONE) return true;
        if (rc != SQLITE_ROW) {
            if (error) *error = sqlite3_errmsg(db);
            return false;
        }
        const auto* p = sqlite3_column_text(st.s, 0);
        out.emplace_back(p ? reinterpret_cast<const char*>(p) : "");
    }
}

}  // namespace

void check_store_before_open(const std::filesystem::path& store, const std::filesystem::path& results_dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::set<std::string> known;
    const std::string where = "results store " + store.string();
    if (fs::exists(store, ec)) {
        if (!fs::is_regular_file(store, ec)) throw StoreCheckError(where + " is not a file");
        if (fs::file_size(store, ec) == 0)
            throw StoreCheckError(where + " is an empty file (0 bytes), not a store; move it away if the results in " +
                                  results_dir.string() + " are to be served by a new store");
        Db db;
        if (sqlite3_open_v2(store.c_str(), &db.db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
            throw StoreCheckError(where + " cannot be opened: " + sqlite3_errmsg(db.db));
        std::vector<std::string> check;
        std::string error;
        if (!rows(db.db, "PRAGMA quick_check", check, &error))
            throw StoreCheckError(where + " is not a usable SQLite database: " + error);
        if (check.empty() || check.front() != "ok") {
            std::string first = check.empty() ? std::string("no answer") : check.front();
            for (char& c : first)
                if (c == '\n') c = ' ';  // one line
            throw StoreCheckError(where + " is damaged (SQLite quick_check: " + first +
                                  "); restore it from a backup or move it away");
        }
        std::vector<std::string> ids;
        if (rows(db.db, "SELECT case_id FROM cases", ids, nullptr)) known.insert(ids.begin(), ids.end());
        ids.clear();
        if (rows(db.db, "SELECT study_id FROM studies", ids, nullptr)) known.insert(ids.begin(), ids.end());
    }
    std::vector<std::string> strangers;
    std::size_t count = 0;
    if (fs::is_directory(results_dir, ec))
        for (const auto& e : fs::directory_iterator(results_dir, ec)) {
            if (!e.is_directory(ec)) continue;
            const bool finished = fs::exists(e.path() / "summary.json", ec) || fs::exists(e.path() / "study.json", ec);
            const std::string id = e.path().filename().string();
            if (finished && !known.count(id)) {
                ++count;
                if (strangers.size() < 3) strangers.push_back(id);
            }
        }
    if (count > 0) {
        std::string list;
        for (const auto& s : strangers) list += (list.empty() ? "" : ", ") + s;
        throw StoreCheckError(results_dir.string() + " holds " + std::to_string(count) +
                              " finished case or study folder(s) that " + where + " does not know (" + list +
                              (count > strangers.size() ? ", ..." : "") +
                              "): the store does not belong to these results; pass the matching --store, or another "
                              "--results");
    }
}

}  // namespace ragmop::coordinator
