// SPDX-License-Identifier: GPL-3.0-or-later
#include "registry_store.h"

#include "formats/file_policy.h"
#include "formats/text.h"

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <limits>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark::registry_detail
{
// SQLite's result codes that mean the file could not be written (rather
// than a file that is not a usable registry).
bool WriteFailure(int rc)
{
  const int primary = rc & 0xff;
  return primary == SQLITE_FULL || primary == SQLITE_IOERR || primary == SQLITE_READONLY ||
         primary == SQLITE_CANTOPEN;
}

[[noreturn]] void Fail(sqlite3* db, int rc, const std::string& context)
{
  const std::string why = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  if (WriteFailure(rc))
    throw RegistryWriteError(
      context + ": " + why + " (the registry could not be written; it is as it was before)");
  throw RegistryError(context + ": " + why);
}

// Doubles in MACs and exports: exact (17 significant digits).
std::string Num(double v)
{
  return NumberWithDigits(v, 17);
}

// The authenticated text of a row: its table and fields, each
// length-prefixed so that no two rows share a text.
std::string RowText(const std::string& table, const std::vector<std::string>& fields)
{
  std::string t = table;
  for (const auto& f : fields)
    t += "|" + std::to_string(f.size()) + ":" + f;
  return t;
}

std::vector<std::string> Fields(const ModelRow& m)
{
  return { m.name,
    m.sha256,
    std::to_string(m.bytes),
    std::to_string(m.vertices),
    std::to_string(m.faces),
    Num(m.diagonal),
    Num(m.area),
    m.shape };
}
std::vector<std::string> Fields(const LicenseeRow& l)
{
  return { l.name, std::to_string(l.codeword_index) };
}
// Version 3's copy fields (no key fingerprint): the upgrade checks them.
std::vector<std::string> FieldsV3(const CopyRow& c)
{
  return { c.model,
    c.licensee,
    c.method,
    c.options,
    Num(c.strength),
    std::to_string(c.unreached_bits),
    c.codeword,
    c.output,
    c.output_sha256,
    c.record,
    c.record_sha256 };
}
std::vector<std::string> Fields(const CopyRow& c)
{
  auto f = FieldsV3(c);
  f.push_back(c.key_fingerprint);
  return f;
}

// A reading as JSON text: exact doubles, non-finite values as null.
std::string ReadingText(const std::vector<double>& v)
{
  std::string t = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    t += (i ? "," : "") + (std::isfinite(v[i]) ? Num(v[i]) : std::string("null"));
  return t + "]";
}
std::vector<double> ParseReading(const std::string& text)
{
  const nlohmann::json j = ParseJsonBounded(text, 2);
  std::vector<double> v;
  if (!j.is_array())
    return v;
  for (const auto& x : j)
    v.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
  return v;
}
std::vector<std::string> FieldsV3(const ReferenceRow& r)
{
  return { r.model, r.method, r.options, ReadingText(r.pattern), ReadingText(r.complement) };
}
std::vector<std::string> Fields(const ReferenceRow& r)
{
  auto f = FieldsV3(r);
  f.push_back(r.key_fingerprint);
  return f;
}

std::string NowUtc()
{
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return b;
}

// Version 4's schema, object by object: what sqlite_master must hold.
const char* kSchema = R"SQL(
CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE models(name TEXT PRIMARY KEY, sha256 TEXT NOT NULL, bytes INTEGER NOT NULL,
  vertices INTEGER NOT NULL, faces INTEGER NOT NULL, diagonal REAL NOT NULL, area REAL NOT NULL,
  shape TEXT NOT NULL, mac TEXT NOT NULL);
CREATE TABLE licensees(name TEXT PRIMARY KEY, codeword_index INTEGER NOT NULL UNIQUE,
  mac TEXT NOT NULL);
CREATE TABLE copies(model TEXT NOT NULL, licensee TEXT NOT NULL, method TEXT NOT NULL,
  options TEXT NOT NULL, strength REAL NOT NULL, unreached_bits INTEGER NOT NULL,
  codeword TEXT NOT NULL, output TEXT NOT NULL, output_sha256 TEXT NOT NULL,
  record TEXT NOT NULL, record_sha256 TEXT NOT NULL, key_fingerprint TEXT NOT NULL,
  created TEXT NOT NULL, mac TEXT NOT NULL, PRIMARY KEY(model, licensee, method, options));
CREATE TABLE reference_readings(model TEXT NOT NULL, method TEXT NOT NULL,
  options TEXT NOT NULL, key_fingerprint TEXT NOT NULL, pattern TEXT NOT NULL,
  complement TEXT NOT NULL, mac TEXT NOT NULL,
  PRIMARY KEY(model, method, options, key_fingerprint));
CREATE TABLE heads(seq INTEGER PRIMARY KEY, rows INTEGER NOT NULL, sum TEXT NOT NULL,
  head TEXT NOT NULL);
)SQL";

using SchemaObject = std::array<std::string, 4>;

std::vector<SchemaObject> SchemaObjects(sqlite3* db, const std::string& context)
{
  Statement s(
    db, "SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY type, name", context);
  std::vector<SchemaObject> out;
  while (s.Step())
    out.push_back({ s.Text(0), s.Text(1), s.Text(2), s.Type(3) == SQLITE_NULL ? "" : s.Text(3) });
  return out;
}

// The connection's defences, before anything of the file is read: no
// triggers, views or untrusted schema functions, defensive mode (no
// writable schema, no direct page writes), no extensions.
void Harden(sqlite3* db, const std::string& context)
{
  int ignored = 0;
  sqlite3_db_config(db, SQLITE_DBCONFIG_DEFENSIVE, 1, &ignored);
  sqlite3_db_config(db, SQLITE_DBCONFIG_TRUSTED_SCHEMA, 0, &ignored);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_TRIGGER, 0, &ignored);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_VIEW, 0, &ignored);
  sqlite3_db_config(db, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, &ignored);
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, 10000);
  char* err = nullptr;
  if (sqlite3_exec(db, "PRAGMA trusted_schema = OFF", nullptr, nullptr, &err) != SQLITE_OK)
  {
    const std::string why = err ? err : "unknown error";
    sqlite3_free(err);
    throw RegistryError(context + ": " + why);
  }
}

const std::vector<SchemaObject>& ExpectedSchema()
{
  static const std::vector<SchemaObject> objects = []
  {
    sqlite3* db = nullptr;
    if (sqlite3_open_v2(":memory:", &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK)
      throw RegistryError("registry: cannot open an in-memory database");
    char* err = nullptr;
    if (sqlite3_exec(db, kSchema, nullptr, nullptr, &err) != SQLITE_OK)
    {
      const std::string why = err ? err : "";
      sqlite3_free(err);
      sqlite3_close(db);
      throw RegistryError("registry: the schema does not compile: " + why);
    }
    auto o = SchemaObjects(db, "registry schema");
    sqlite3_close(db);
    return o;
  }();
  return objects;
}

// What differs between the file's schema and version 4's, for a person;
// "" when they are the same.
std::string SchemaDifference(const std::vector<SchemaObject>& have)
{
  const auto& want = ExpectedSchema();
  std::set<SchemaObject> w(want.begin(), want.end());
  for (const auto& o : have)
    if (!w.count(o))
    {
      bool known = false;
      for (const auto& x : want)
        known = known || (x[0] == o[0] && x[1] == o[1]);
      return (known ? "a changed " : "an unexpected ") + o[0] + " " +
             JsonText(nlohmann::json(o[1]));
    }
  std::set<SchemaObject> h(have.begin(), have.end());
  for (const auto& o : want)
    if (!h.count(o))
      return "no " + o[0] + " " + o[1];
  return "";
}

bool IsHex64(const std::string& s)
{
  if (s.size() != 64)
    return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')))
      return false;
  return true;
}

// The path given, checked and made absolute (its folder resolved; the
// name kept, so that a final link is not followed): an absolute path is
// never taken as an SQLite URI.
std::string RegistryFile(const std::string& path, bool create)
{
  if (path.empty())
    throw RegistryError("no registry file given");
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0)
  {
    if (S_ISLNK(st.st_mode))
      throw RegistryError("registry " + path +
                          " is a symbolic link: give the registry's own file (links are not "
                          "followed, so that a registry cannot be misplaced)");
    if (!S_ISREG(st.st_mode))
      throw RegistryError("registry " + path + " is not a regular file");
  }
  else if (!create)
    throw RegistryError("registry " + path + ": no such file");
  const std::string real = RealLocation(path);
  if (real.empty())
    throw RegistryError("registry " + path + ": its folder does not exist");
  return real;
}

// The version an unexpected schema's meta claims, read without trusting
// anything else of it ("" when there is none).
std::string ClaimedVersion(sqlite3* db)
{
  sqlite3_stmt* s = nullptr;
  std::string v;
  if (sqlite3_prepare_v2(
        db, "SELECT value FROM meta WHERE name = 'schema_version'", -1, &s, nullptr) == SQLITE_OK &&
      sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0))
    v = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  return v;
}

// Whether every object is a table of an older registry or an index SQLite
// makes for a key (nothing a person or an attacker added).
bool PlainOldSchema(const std::vector<SchemaObject>& objects)
{
  static const std::set<std::string> tables = {
    "meta", "models", "licensees", "copies", "reference_readings"
  };
  for (const auto& o : objects)
  {
    if (o[0] == "table" && tables.count(o[1]))
      continue;
    if (o[0] == "index" && o[3].empty() && o[1].rfind("sqlite_autoindex_", 0) == 0 &&
        tables.count(o[2]))
      continue;
    return false;
  }
  return true;
}
} // namespace meshmark::registry_detail
