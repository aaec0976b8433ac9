// SPDX-License-Identifier: GPL-3.0-or-later
#include "registry.h"

#include "keyed_prf.h"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>

namespace meshmark
{
namespace
{
// One prepared statement, finalized on scope exit.
class Statement
{
public:
  Statement(sqlite3* db, const std::string& sql)
    : Db(db)
  {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &S, nullptr) != SQLITE_OK)
      throw RegistryError(std::string("registry: ") + sqlite3_errmsg(db) + " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(S); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& Bind(int i, const std::string& v)
  {
    sqlite3_bind_text(S, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& Bind(int i, std::int64_t v)
  {
    sqlite3_bind_int64(S, i, v);
    return *this;
  }
  Statement& Bind(int i, double v)
  {
    sqlite3_bind_double(S, i, v);
    return *this;
  }
  /// Steps once: true while a row is available.
  bool Step()
  {
    const int rc = sqlite3_step(S);
    if (rc == SQLITE_ROW)
      return true;
    if (rc == SQLITE_DONE)
      return false;
    throw RegistryError(std::string("registry: ") + sqlite3_errmsg(Db));
  }
  std::string Text(int c) const
  {
    const unsigned char* t = sqlite3_column_text(S, c);
    return t ? std::string(reinterpret_cast<const char*>(t),
                 static_cast<std::size_t>(sqlite3_column_bytes(S, c)))
             : std::string();
  }
  std::int64_t Int(int c) const { return sqlite3_column_int64(S, c); }
  double Real(int c) const { return sqlite3_column_double(S, c); }
  bool IsNull(int c) const { return sqlite3_column_type(S, c) == SQLITE_NULL; }

private:
  sqlite3* Db;
  sqlite3_stmt* S = nullptr;
};

// Doubles in MACs and exports: exact (17 significant digits).
std::string Num(double v)
{
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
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
std::vector<std::string> Fields(const CopyRow& c)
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
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  std::vector<double> v;
  if (!j.is_array())
    return v;
  for (const auto& x : j)
    v.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
  return v;
}
std::vector<std::string> Fields(const ReferenceRow& r)
{
  return { r.model, r.method, r.options, ReadingText(r.pattern), ReadingText(r.complement) };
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

const char* kSchema = R"SQL(
CREATE TABLE IF NOT EXISTS meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS models(name TEXT PRIMARY KEY, sha256 TEXT NOT NULL,
  bytes INTEGER NOT NULL, vertices INTEGER NOT NULL, faces INTEGER NOT NULL,
  diagonal REAL NOT NULL DEFAULT 0, area REAL NOT NULL DEFAULT 0,
  shape TEXT NOT NULL DEFAULT '[]', mac TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS licensees(name TEXT PRIMARY KEY,
  codeword_index INTEGER NOT NULL UNIQUE, mac TEXT NOT NULL DEFAULT '');
CREATE TABLE IF NOT EXISTS copies(model TEXT NOT NULL REFERENCES models(name),
  licensee TEXT NOT NULL REFERENCES licensees(name), method TEXT NOT NULL,
  options TEXT NOT NULL, strength REAL NOT NULL, unreached_bits INTEGER NOT NULL DEFAULT 0,
  codeword TEXT NOT NULL, output TEXT NOT NULL, output_sha256 TEXT NOT NULL,
  record TEXT NOT NULL DEFAULT '', record_sha256 TEXT NOT NULL DEFAULT '',
  created TEXT NOT NULL, mac TEXT NOT NULL DEFAULT '',
  PRIMARY KEY(model, licensee, method, options));
CREATE TABLE IF NOT EXISTS reference_readings(model TEXT NOT NULL REFERENCES models(name),
  method TEXT NOT NULL, options TEXT NOT NULL, pattern TEXT NOT NULL, complement TEXT NOT NULL,
  mac TEXT NOT NULL DEFAULT '', PRIMARY KEY(model, method, options));
)SQL";
} // namespace

struct Registry::Impl
{
  sqlite3* db = nullptr;
  std::string key, path;
  int opened_version = Registry::kSchemaVersion;

  ~Impl()
  {
    if (db)
      sqlite3_close(db);
  }
  void Exec(const std::string& sql)
  {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK)
    {
      const std::string why = err ? err : "unknown error";
      sqlite3_free(err);
      throw RegistryError("registry " + path + ": " + why);
    }
  }
  // work() in one transaction: committed, or rolled back on any exception.
  template<typename F>
  void InTransaction(F&& work)
  {
    Exec("BEGIN IMMEDIATE");
    try
    {
      work();
      Exec("COMMIT");
    }
    catch (...)
    {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
  std::string Mac(const std::string& text) const { return KeyedMac(key, "registry-row", text); }
  std::optional<std::string> Meta(const std::string& name) const
  {
    Statement s(db, "SELECT value FROM meta WHERE name = ?");
    s.Bind(1, name);
    if (!s.Step())
      return std::nullopt;
    return s.Text(0);
  }
  void SetMeta(const std::string& name, const std::string& value)
  {
    Statement s(db, "INSERT OR REPLACE INTO meta(name, value) VALUES(?, ?)");
    s.Bind(1, name).Bind(2, value).Step();
  }
  bool HasTable(const std::string& table) const
  {
    Statement s(db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
    s.Bind(1, table);
    s.Step();
    return s.Int(0) > 0;
  }
  bool HasColumn(const std::string& table, const std::string& column) const
  {
    Statement s(db, "PRAGMA table_info(" + table + ")");
    while (s.Step())
      if (s.Text(1) == column)
        return true;
    return false;
  }

  // Every row's stored MAC in key order, checked against its content.
  // Returns the digest text (row count and MACs).
  std::string CheckRows(bool check) const
  {
    std::string all;
    std::size_t rows = 0;
    auto verify = [&](const std::string& table,
                    const std::string& id,
                    const std::vector<std::string>& fields,
                    const std::string& mac)
    {
      if (check && !MacEqual(mac, Mac(RowText(table, fields))))
        throw RegistryError("registry " + path + " has been modified outside meshmark (table " +
                            table + ", row " + id + "): refusing to use it");
      all += mac;
      ++rows;
    };
    for (const auto& m : LoadModels())
      verify("models", m.first.name, Fields(m.first), m.second);
    for (const auto& l : LoadLicensees())
      verify("licensees", l.first.name, Fields(l.first), l.second);
    for (const auto& c : LoadCopies())
      verify("copies", c.first.model + "/" + c.first.licensee, Fields(c.first), c.second);
    if (HasTable("reference_readings"))
      for (const auto& r : LoadReferences())
        verify(
          "reference_readings", r.first.model + "/" + r.first.method, Fields(r.first), r.second);
    return std::to_string(rows) + ":" + all;
  }
  std::string Digest() const { return KeyedMac(key, "registry-digest", CheckRows(false)); }
  void UpdateDigest() { SetMeta("digest", Digest()); }

  std::vector<std::pair<ModelRow, std::string>> LoadModels(const std::string& where = "",
    const std::string& arg = "") const
  {
    Statement s(db,
      "SELECT name, sha256, bytes, vertices, faces, diagonal, area, shape, mac FROM models " +
        where + " ORDER BY name");
    if (!arg.empty())
      s.Bind(1, arg);
    std::vector<std::pair<ModelRow, std::string>> out;
    while (s.Step())
    {
      ModelRow m;
      m.name = s.Text(0);
      m.sha256 = s.Text(1);
      m.bytes = s.Int(2);
      m.vertices = s.Int(3);
      m.faces = s.Int(4);
      m.diagonal = s.Real(5);
      m.area = s.Real(6);
      m.shape = s.Text(7);
      out.emplace_back(m, s.Text(8));
    }
    return out;
  }
  std::vector<std::pair<LicenseeRow, std::string>> LoadLicensees() const
  {
    Statement s(db, "SELECT name, codeword_index, mac FROM licensees ORDER BY name");
    std::vector<std::pair<LicenseeRow, std::string>> out;
    while (s.Step())
      out.push_back({ { s.Text(0), s.Int(1) }, s.Text(2) });
    return out;
  }
  std::vector<std::pair<CopyRow, std::string>> LoadCopies(const std::string& where = "",
    const std::vector<std::string>& args = {}) const
  {
    Statement s(db,
      "SELECT model, licensee, method, options, strength, unreached_bits, codeword, output, "
      "output_sha256, record, record_sha256, created, mac FROM copies " +
        where + " ORDER BY model, licensee, method, options");
    for (std::size_t i = 0; i < args.size(); ++i)
      s.Bind(static_cast<int>(i + 1), args[i]);
    std::vector<std::pair<CopyRow, std::string>> out;
    while (s.Step())
    {
      CopyRow c;
      c.model = s.Text(0);
      c.licensee = s.Text(1);
      c.method = s.Text(2);
      c.options = s.Text(3);
      c.strength = s.Real(4);
      c.unreached_bits = s.Int(5);
      c.codeword = s.Text(6);
      c.output = s.Text(7);
      c.output_sha256 = s.Text(8);
      c.record = s.Text(9);
      c.record_sha256 = s.Text(10);
      c.created = s.Text(11);
      out.emplace_back(c, s.Text(12));
    }
    return out;
  }

  std::vector<std::pair<ReferenceRow, std::string>> LoadReferences(const std::string& where = "",
    const std::vector<std::string>& args = {}) const
  {
    Statement s(db,
      "SELECT model, method, options, pattern, complement, mac FROM reference_readings " + where +
        " ORDER BY model, method, options");
    for (std::size_t i = 0; i < args.size(); ++i)
      s.Bind(static_cast<int>(i + 1), args[i]);
    std::vector<std::pair<ReferenceRow, std::string>> out;
    while (s.Step())
    {
      ReferenceRow r;
      r.model = s.Text(0);
      r.method = s.Text(1);
      r.options = s.Text(2);
      r.pattern = ParseReading(s.Text(3));
      r.complement = ParseReading(s.Text(4));
      out.emplace_back(r, s.Text(5));
    }
    return out;
  }

  // A model's row inserted if new; refused if registered with another sha256.
  void EnsureModel(const ModelRow& model)
  {
    auto existing = LoadModels("WHERE name = ?", model.name);
    if (existing.empty())
    {
      Statement s(db,
        "INSERT INTO models(name, sha256, bytes, vertices, faces, diagonal, area, shape, mac) "
        "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)");
      s.Bind(1, model.name)
        .Bind(2, model.sha256)
        .Bind(3, model.bytes)
        .Bind(4, model.vertices)
        .Bind(5, model.faces)
        .Bind(6, model.diagonal)
        .Bind(7, model.area)
        .Bind(8, model.shape)
        .Bind(9, Mac(RowText("models", Fields(model))))
        .Step();
    }
    else if (existing.front().first.sha256 != model.sha256)
      throw RegistryError("model " + model.name +
                          " has changed since it was registered (its sha256 differs): give the "
                          "new version another name");
  }

  // Version 2 -> 3: the reference readings' table (no row changes).
  void UpgradeFromVersion2()
  {
    InTransaction(
      [&]
      {
        Exec(kSchema);
        SetMeta("schema_version", std::to_string(Registry::kSchemaVersion));
        UpdateDigest();
      });
  }

  // Version 1 -> current: the missing columns and tables, then every row
  // authenticated.
  void UpgradeFromVersion1()
  {
    InTransaction(
      [&]
      {
        const std::vector<std::pair<std::string, std::string>> added = {
          { "models", "diagonal REAL NOT NULL DEFAULT 0" },
          { "models", "area REAL NOT NULL DEFAULT 0" },
          { "models", "shape TEXT NOT NULL DEFAULT '[]'" },
          { "models", "mac TEXT NOT NULL DEFAULT ''" },
          { "licensees", "mac TEXT NOT NULL DEFAULT ''" },
          { "copies", "unreached_bits INTEGER NOT NULL DEFAULT 0" },
          { "copies", "record TEXT NOT NULL DEFAULT ''" },
          { "copies", "record_sha256 TEXT NOT NULL DEFAULT ''" },
          { "copies", "mac TEXT NOT NULL DEFAULT ''" },
        };
        for (const auto& a : added)
          if (!HasColumn(a.first, a.second.substr(0, a.second.find(' '))))
            Exec("ALTER TABLE " + a.first + " ADD COLUMN " + a.second);
        Exec(kSchema); // the tables version 1 did not have
        for (const auto& m : LoadModels())
        {
          Statement s(db, "UPDATE models SET mac = ? WHERE name = ?");
          s.Bind(1, Mac(RowText("models", Fields(m.first)))).Bind(2, m.first.name).Step();
        }
        for (const auto& l : LoadLicensees())
        {
          Statement s(db, "UPDATE licensees SET mac = ? WHERE name = ?");
          s.Bind(1, Mac(RowText("licensees", Fields(l.first)))).Bind(2, l.first.name).Step();
        }
        for (const auto& c : LoadCopies())
        {
          Statement s(db,
            "UPDATE copies SET mac = ? WHERE model = ? AND licensee = ? AND method = ? AND "
            "options = ?");
          s.Bind(1, Mac(RowText("copies", Fields(c.first))))
            .Bind(2, c.first.model)
            .Bind(3, c.first.licensee)
            .Bind(4, c.first.method)
            .Bind(5, c.first.options)
            .Step();
        }
        SetMeta("key_fingerprint", KeyFingerprint(key));
        SetMeta("schema_version", std::to_string(Registry::kSchemaVersion));
        UpdateDigest();
      });
  }
};

Registry::Registry(const std::string& path, const std::string& key, bool create)
  : P(new Impl)
{
  P->key = key;
  P->path = path;
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
  if (sqlite3_open_v2(path.c_str(), &P->db, flags, nullptr) != SQLITE_OK)
    throw RegistryError("cannot open the registry " + path + ": " +
                        (P->db ? sqlite3_errmsg(P->db) : "out of memory"));
  sqlite3_busy_timeout(P->db, 10000);
  sqlite3_extended_result_codes(P->db, 1);
  // A file that is not a database fails here, on the first read.
  try
  {
    P->Exec("PRAGMA foreign_keys = ON");
    Statement s(P->db, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = 'meta'");
    s.Step();
    const bool fresh = s.Int(0) == 0;
    if (fresh)
    {
      Statement any(P->db, "SELECT count(*) FROM sqlite_master");
      any.Step();
      if (any.Int(0) != 0)
        throw RegistryError(path + " is an SQLite file but not a MeshMark registry");
      // An empty file opens as an empty database: only a job that issues
      // copies makes a registry (a trace or a listing must not write one).
      if (!create)
        throw RegistryError(path + " is empty: not a MeshMark registry");
      P->InTransaction(
        [&]
        {
          P->Exec(kSchema);
          P->SetMeta("schema_version", std::to_string(kSchemaVersion));
          P->SetMeta("key_fingerprint", KeyFingerprint(key));
          P->SetMeta("created", NowUtc());
          P->UpdateDigest();
        });
      return;
    }
  }
  catch (const RegistryError& e)
  {
    throw RegistryError(std::string(e.what()).find("registry") != std::string::npos
                          ? e.what()
                          : "registry " + path + ": " + e.what());
  }
  const auto version = P->Meta("schema_version");
  if (!version)
    throw RegistryError("registry " + path + " has no schema version: not a MeshMark registry");
  int v = 0;
  try
  {
    v = std::stoi(*version);
  }
  catch (...)
  {
    throw RegistryError("registry " + path + ": bad schema version '" + *version + "'");
  }
  P->opened_version = v;
  if (v > kSchemaVersion)
    throw RegistryError("registry " + path + " has schema version " + std::to_string(v) +
                        ", newer than this meshmark's " + std::to_string(kSchemaVersion));
  if (v < 1)
    throw RegistryError("registry " + path + ": bad schema version " + std::to_string(v));
  if (v == 1)
  {
    P->UpgradeFromVersion1();
    return;
  }
  const auto fp = P->Meta("key_fingerprint");
  if (!fp || !MacEqual(*fp, KeyFingerprint(key)))
    throw RegistryError("registry " + path + " was made with another key");
  const auto digest = P->Meta("digest");
  const std::string want = KeyedMac(key, "registry-digest", P->CheckRows(true));
  if (!digest || !MacEqual(*digest, want))
    throw RegistryError("registry " + path +
                        " has been modified outside meshmark (rows added or removed): refusing "
                        "to use it");
  if (v == 2)
    P->UpgradeFromVersion2(); // after its rows and digest checked as version 2's
}

Registry::~Registry() = default;

const std::string& Registry::Path() const
{
  return P->path;
}

int Registry::OpenedVersion() const
{
  return P->opened_version;
}

std::vector<LicenseeRow> Registry::AddLicensees(const std::vector<std::string>& names)
{
  P->InTransaction(
    [&]
    {
      std::map<std::string, std::int64_t> have;
      std::int64_t next = 0;
      for (const auto& l : P->LoadLicensees())
      {
        have[l.first.name] = l.first.codeword_index;
        next = std::max(next, l.first.codeword_index + 1);
      }
      bool added = false;
      for (const auto& n : names)
      {
        if (have.count(n))
          continue;
        LicenseeRow row{ n, next++ };
        Statement s(P->db, "INSERT INTO licensees(name, codeword_index, mac) VALUES(?, ?, ?)");
        s.Bind(1, row.name)
          .Bind(2, row.codeword_index)
          .Bind(3, P->Mac(RowText("licensees", Fields(row))))
          .Step();
        have[n] = row.codeword_index;
        added = true;
      }
      if (added)
        P->UpdateDigest();
    });
  return Licensees();
}

std::optional<ModelRow> Registry::FindModel(const std::string& name) const
{
  auto rows = P->LoadModels("WHERE name = ?", name);
  if (rows.empty())
    return std::nullopt;
  return rows.front().first;
}

std::optional<CopyRow> Registry::FindCopy(const std::string& model,
  const std::string& licensee,
  const std::string& method,
  const std::string& options) const
{
  auto rows = P->LoadCopies("WHERE model = ? AND licensee = ? AND method = ? AND options = ?",
    { model, licensee, method, options });
  if (rows.empty())
    return std::nullopt;
  return rows.front().first;
}

void Registry::RecordCopy(const ModelRow& model, const CopyRow& copy)
{
  P->InTransaction(
    [&]
    {
      P->EnsureModel(model);
      Statement s(P->db,
        "INSERT OR REPLACE INTO copies(model, licensee, method, options, strength, unreached_bits, "
        "codeword, output, output_sha256, record, record_sha256, created, mac) "
        "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
      s.Bind(1, copy.model)
        .Bind(2, copy.licensee)
        .Bind(3, copy.method)
        .Bind(4, copy.options)
        .Bind(5, copy.strength)
        .Bind(6, copy.unreached_bits)
        .Bind(7, copy.codeword)
        .Bind(8, copy.output)
        .Bind(9, copy.output_sha256)
        .Bind(10, copy.record)
        .Bind(11, copy.record_sha256)
        .Bind(12, copy.created.empty() ? NowUtc() : copy.created)
        .Bind(13, P->Mac(RowText("copies", Fields(copy))))
        .Step();
      P->UpdateDigest();
    });
}

void Registry::RecordReference(const ModelRow& model, const ReferenceRow& r)
{
  P->InTransaction(
    [&]
    {
      P->EnsureModel(model);
      Statement s(P->db,
        "INSERT OR REPLACE INTO reference_readings(model, method, options, pattern, complement, "
        "mac) VALUES(?, ?, ?, ?, ?, ?)");
      s.Bind(1, r.model)
        .Bind(2, r.method)
        .Bind(3, r.options)
        .Bind(4, ReadingText(r.pattern))
        .Bind(5, ReadingText(r.complement))
        .Bind(6, P->Mac(RowText("reference_readings", Fields(r))))
        .Step();
      P->UpdateDigest();
    });
}

std::optional<ReferenceRow> Registry::FindReference(const std::string& model,
  const std::string& method,
  const std::string& options) const
{
  auto rows =
    P->LoadReferences("WHERE model = ? AND method = ? AND options = ?", { model, method, options });
  if (rows.empty())
    return std::nullopt;
  return rows.front().first;
}

std::vector<ReferenceRow> Registry::References() const
{
  std::vector<ReferenceRow> out;
  for (auto& r : P->LoadReferences())
    out.push_back(r.first);
  return out;
}

std::vector<ModelRow> Registry::Models() const
{
  std::vector<ModelRow> out;
  for (auto& m : P->LoadModels())
    out.push_back(m.first);
  return out;
}

std::vector<LicenseeRow> Registry::Licensees() const
{
  std::vector<LicenseeRow> out;
  for (auto& l : P->LoadLicensees())
    out.push_back(l.first);
  return out;
}

std::vector<CopyRow> Registry::Copies() const
{
  std::vector<CopyRow> out;
  for (auto& c : P->LoadCopies())
    out.push_back(c.first);
  return out;
}

void to_json(nlohmann::json& j, const ModelRow& m)
{
  j = { { "name", m.name },
    { "sha256", m.sha256 },
    { "bytes", m.bytes },
    { "vertices", m.vertices },
    { "faces", m.faces },
    { "diagonal", m.diagonal },
    { "area", m.area },
    { "shape", m.shape } };
}

void from_json(const nlohmann::json& j, ModelRow& m)
{
  j.at("name").get_to(m.name);
  j.at("sha256").get_to(m.sha256);
  j.at("bytes").get_to(m.bytes);
  j.at("vertices").get_to(m.vertices);
  j.at("faces").get_to(m.faces);
  j.at("diagonal").get_to(m.diagonal);
  j.at("area").get_to(m.area);
  j.at("shape").get_to(m.shape);
}

void to_json(nlohmann::json& j, const CopyRow& c)
{
  j = { { "model", c.model },
    { "licensee", c.licensee },
    { "method", c.method },
    { "options", c.options },
    { "strength", c.strength },
    { "unreached_bits", c.unreached_bits },
    { "codeword", c.codeword },
    { "output", c.output },
    { "output_sha256", c.output_sha256 },
    { "record", c.record },
    { "record_sha256", c.record_sha256 },
    { "created", c.created } };
}

void from_json(const nlohmann::json& j, CopyRow& c)
{
  j.at("model").get_to(c.model);
  j.at("licensee").get_to(c.licensee);
  j.at("method").get_to(c.method);
  j.at("options").get_to(c.options);
  j.at("strength").get_to(c.strength);
  j.at("unreached_bits").get_to(c.unreached_bits);
  j.at("codeword").get_to(c.codeword);
  j.at("output").get_to(c.output);
  j.at("output_sha256").get_to(c.output_sha256);
  j.at("record").get_to(c.record);
  j.at("record_sha256").get_to(c.record_sha256);
  c.created = j.value("created", "");
}

void to_json(nlohmann::json& j, const ReferenceRow& r)
{
  // Non-finite values as null (nlohmann writes NaN as null too).
  j = { { "model", r.model },
    { "method", r.method },
    { "options", r.options },
    { "pattern", nlohmann::json::parse(ReadingText(r.pattern)) },
    { "complement", nlohmann::json::parse(ReadingText(r.complement)) } };
}

void from_json(const nlohmann::json& j, ReferenceRow& r)
{
  j.at("model").get_to(r.model);
  j.at("method").get_to(r.method);
  j.at("options").get_to(r.options);
  r.pattern = ParseReading(j.at("pattern").dump());
  r.complement = ParseReading(j.at("complement").dump());
}

nlohmann::json Registry::Export() const
{
  using nlohmann::json;
  json models = json::array(), licensees = json::array(), copies = json::array();
  for (const auto& m : Models())
  {
    json row = m;
    row["shape"] = json::parse(m.shape, nullptr, false);
    models.push_back(row);
  }
  for (const auto& l : Licensees())
    licensees.push_back({ { "name", l.name }, { "codeword_index", l.codeword_index } });
  for (const auto& c : Copies())
  {
    json row = c;
    row["options"] = json::parse(c.options, nullptr, false);
    copies.push_back(row);
  }
  json references = json::array();
  for (const auto& r : References())
  {
    json row = r;
    row["options"] = json::parse(r.options, nullptr, false);
    references.push_back(row);
  }
  return { { "schema_version", kSchemaVersion },
    { "key_fingerprint", P->Meta("key_fingerprint").value_or("") },
    { "models", models },
    { "licensees", licensees },
    { "copies", copies },
    { "reference_readings", references } };
}
} // namespace meshmark
