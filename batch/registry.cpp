// SPDX-License-Identifier: GPL-3.0-or-later
#include "registry.h"

#include "crypto/keyed_prf.h"
#include "formats/file_policy.h"
#include "formats/text.h"
#include "licensee_names.h"

#include <nlohmann/json.hpp>
#include <sqlite3.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark
{
namespace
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

// One prepared statement, finalized on scope exit.
class Statement
{
public:
  Statement(sqlite3* db, const std::string& sql, const std::string& context = "registry")
    : Db(db)
    , Context(context)
  {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &S, nullptr);
    if (rc != SQLITE_OK)
      Fail(db, rc, Context);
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
    Fail(Db, rc, Context);
  }
  void Reset()
  {
    sqlite3_reset(S);
    sqlite3_clear_bindings(S);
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
  int Type(int c) const { return sqlite3_column_type(S, c); }

private:
  sqlite3* Db;
  std::string Context;
  sqlite3_stmt* S = nullptr;
};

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

// An object of the schema: type, name, table, SQL text.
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

// The multiset hash: the sum modulo 2^256 of 32-byte terms (little-endian
// 64-bit words), as 64 hex digits.
struct SetSum
{
  std::array<std::uint64_t, 4> w{ 0, 0, 0, 0 };
  void Add(const std::array<unsigned char, 32>& t, bool subtract = false)
  {
    std::array<std::uint64_t, 4> x{};
    for (int i = 0; i < 4; ++i)
      for (int b = 0; b < 8; ++b)
        x[static_cast<std::size_t>(i)] |=
          static_cast<std::uint64_t>(t[static_cast<std::size_t>(8 * i + b)]) << (8 * b);
    if (subtract)
    {
      // Two's complement: ~x + 1.
      unsigned carry = 1;
      for (auto& v : x)
      {
        v = ~v;
        const std::uint64_t r = v + carry;
        carry = (carry && r == 0) ? 1 : 0;
        v = r;
      }
    }
    unsigned carry = 0;
    for (std::size_t i = 0; i < 4; ++i)
    {
      const std::uint64_t a = w[i], r = a + x[i];
      const unsigned c1 = r < a ? 1 : 0;
      const std::uint64_t r2 = r + carry;
      const unsigned c2 = r2 < r ? 1 : 0;
      w[i] = r2;
      carry = c1 | c2;
    }
  }
  std::string Hex() const
  {
    char b[65];
    for (int i = 0; i < 4; ++i)
      std::snprintf(b + 16 * i,
        17,
        "%016llx",
        static_cast<unsigned long long>(w[static_cast<std::size_t>(3 - i)]));
    return std::string(b, 64);
  }
  static bool FromHex(const std::string& h, SetSum& s)
  {
    if (h.size() != 64)
      return false;
    for (char c : h)
      if (!std::isxdigit(static_cast<unsigned char>(c)) ||
          std::isupper(static_cast<unsigned char>(c)))
        return false;
    for (int i = 0; i < 4; ++i)
      s.w[static_cast<std::size_t>(3 - i)] =
        std::stoull(h.substr(static_cast<std::size_t>(16 * i), 16), nullptr, 16);
    return true;
  }
};

bool IsHex64(const std::string& s)
{
  if (s.size() != 64)
    return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f')))
      return false;
  return true;
}

struct HeadRow
{
  std::int64_t seq = 0, rows = 0;
  std::string sum, head;
};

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
} // namespace

// ------------------------------------------------------------------ heads

std::string RegistryHead::Text() const
{
  return std::to_string(seq) + ":" + digest;
}

RegistryHead RegistryHead::Parse(const std::string& text)
{
  const auto colon = text.find(':');
  RegistryHead h;
  if (colon == std::string::npos || colon == 0 || colon > 18)
    throw std::invalid_argument("a registry head is SEQ:DIGEST (as `meshmark registry head` prints "
                                "it), not '" +
                                text.substr(0, 100) + "'");
  for (std::size_t i = 0; i < colon; ++i)
    if (!std::isdigit(static_cast<unsigned char>(text[i])))
      throw std::invalid_argument("a registry head's sequence number is a decimal number");
  h.seq = std::stoll(text.substr(0, colon));
  h.digest = text.substr(colon + 1);
  if (!IsHex64(h.digest) || h.seq < 1)
    throw std::invalid_argument(
      "a registry head is SEQ:DIGEST with SEQ >= 1 and 64 lowercase hex digits");
  return h;
}

// ------------------------------------------------------------------- impl

struct Registry::Impl
{
  sqlite3* db = nullptr;
  std::string key, path, file, fingerprint;
  std::unique_ptr<KeyedMacer> rowMac, setMac, headMac;
  RegistryHead head;
  std::vector<std::string> warnings;

  ~Impl()
  {
    if (db)
      sqlite3_close(db);
  }
  std::string Context() const { return "registry " + path; }
  void SetKey(const std::string& k)
  {
    key = k;
    fingerprint = meshmark::KeyFingerprint(k);
    rowMac = std::make_unique<KeyedMacer>(k, "registry-row");
    setMac = std::make_unique<KeyedMacer>(k, "registry-set");
    headMac = std::make_unique<KeyedMacer>(k, "registry-head");
  }
  void Exec(const std::string& sql)
  {
    char* err = nullptr;
    const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
    if (rc != SQLITE_OK)
    {
      sqlite3_free(err);
      Fail(db, rc, Context());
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
  std::string Mac(const std::string& text) const { return rowMac->Mac(text); }
  std::array<unsigned char, 32> Term(const std::string& table, const std::string& mac) const
  {
    return setMac->MacBytes(table + "|" + mac);
  }
  std::string HeadMac(std::int64_t seq,
    std::int64_t rows,
    const std::string& sum,
    const std::string& previous) const
  {
    return headMac->Mac("meshmark-registry|" + std::to_string(Registry::kSchemaVersion) + "|" +
                        fingerprint + "|" + std::to_string(seq) + "|" + std::to_string(rows) + "|" +
                        sum + "|" + previous);
  }
  std::optional<std::string> Meta(const std::string& name) const
  {
    Statement s(db, "SELECT value FROM meta WHERE name = ?", Context());
    s.Bind(1, name);
    if (!s.Step())
      return std::nullopt;
    return s.Text(0);
  }
  void SetMeta(const std::string& name, const std::string& value)
  {
    Statement s(db, "INSERT OR REPLACE INTO meta(name, value) VALUES(?, ?)", Context());
    s.Bind(1, name).Bind(2, value).Step();
  }

  std::optional<HeadRow> LoadHead(const std::string& where, std::int64_t seq = 0) const
  {
    Statement s(db, "SELECT seq, rows, sum, head FROM heads " + where, Context());
    if (seq > 0)
      s.Bind(1, seq);
    if (!s.Step())
      return std::nullopt;
    return HeadRow{ s.Int(0), s.Int(1), s.Text(2), s.Text(3) };
  }
  std::optional<HeadRow> LastHead() const { return LoadHead("ORDER BY seq DESC LIMIT 1"); }
  std::optional<HeadRow> HeadAt(std::int64_t seq) const { return LoadHead("WHERE seq = ?", seq); }

  // The last head, authenticated (its MAC over its fields and its
  // predecessor's head).
  HeadRow CheckedLastHead() const
  {
    const auto last = LastHead();
    if (!last)
      throw RegistryError(Context() + " has no head: it has been modified outside meshmark");
    const std::string previous =
      last->seq > 1 ? HeadAt(last->seq - 1).value_or(HeadRow{}).head : "";
    if (!IsHex64(last->head) || !IsHex64(last->sum) ||
        !MacEqual(last->head, HeadMac(last->seq, last->rows, last->sum, previous)))
      throw RegistryError(Context() +
                          " has been modified outside meshmark (its head does not authenticate): "
                          "refusing to use it");
    return *last;
  }

  // Appends the next head for the given state (inside a transaction).
  void AppendHead(const HeadRow& last, std::int64_t rows, const SetSum& sum)
  {
    HeadRow next{ last.seq + 1, rows, sum.Hex(), "" };
    next.head = HeadMac(next.seq, next.rows, next.sum, last.head);
    Statement s(db, "INSERT INTO heads(seq, rows, sum, head) VALUES(?, ?, ?, ?)", Context());
    s.Bind(1, next.seq).Bind(2, next.rows).Bind(3, next.sum).Bind(4, next.head).Step();
    pendingHead = { next.seq, next.head };
  }
  RegistryHead pendingHead;

  // A commit: work(rows, sum) changes the rows and the state; then the
  // next head. O(1) in the rows already there.
  template<typename F>
  void Commit(F&& work)
  {
    InTransaction(
      [&]
      {
        const HeadRow last = CheckedLastHead();
        SetSum sum;
        SetSum::FromHex(last.sum, sum);
        std::int64_t rows = last.rows;
        work(rows, sum);
        AppendHead(last, rows, sum);
      });
    head = pendingHead;
  }

  // Rows, streamed in key order.
  void ForEachModel(const std::function<void(const ModelRow&, const std::string&)>& f,
    const std::string& where = "",
    const std::string& arg = "") const
  {
    Statement s(db,
      "SELECT name, sha256, bytes, vertices, faces, diagonal, area, shape, mac FROM models " +
        where + " ORDER BY name",
      Context());
    if (!where.empty())
      s.Bind(1, arg);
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
      f(m, s.Text(8));
    }
  }
  void ForEachLicensee(const std::function<void(const LicenseeRow&, const std::string&)>& f) const
  {
    Statement s(db, "SELECT name, codeword_index, mac FROM licensees ORDER BY name", Context());
    while (s.Step())
      f(LicenseeRow{ s.Text(0), s.Int(1) }, s.Text(2));
  }
  void ForEachCopy(const std::function<void(const CopyRow&, const std::string&)>& f,
    const std::string& where = "",
    const std::vector<std::string>& args = {}) const
  {
    Statement s(db,
      "SELECT model, licensee, method, options, strength, unreached_bits, codeword, output, "
      "output_sha256, record, record_sha256, key_fingerprint, created, mac FROM copies " +
        where + " ORDER BY model, licensee, method, options",
      Context());
    for (std::size_t i = 0; i < args.size(); ++i)
      s.Bind(static_cast<int>(i + 1), args[i]);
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
      c.key_fingerprint = s.Text(11);
      c.created = s.Text(12);
      f(c, s.Text(13));
    }
  }
  void ForEachReference(const std::function<void(const ReferenceRow&, const std::string&)>& f,
    const std::string& where = "",
    const std::vector<std::string>& args = {}) const
  {
    Statement s(db,
      "SELECT model, method, options, key_fingerprint, pattern, complement, mac FROM "
      "reference_readings " +
        where + " ORDER BY model, method, options, key_fingerprint",
      Context());
    for (std::size_t i = 0; i < args.size(); ++i)
      s.Bind(static_cast<int>(i + 1), args[i]);
    while (s.Step())
    {
      ReferenceRow r;
      r.model = s.Text(0);
      r.method = s.Text(1);
      r.options = s.Text(2);
      r.key_fingerprint = s.Text(3);
      r.pattern = ParseReading(s.Text(4));
      r.complement = ParseReading(s.Text(5));
      f(r, s.Text(6));
    }
  }

  // Every row's MAC checked against its content; the rows' count and
  // multiset sum.
  std::pair<std::int64_t, SetSum> CheckRows() const
  {
    std::int64_t rows = 0;
    SetSum sum;
    auto verify = [&](const std::string& table,
                    const std::string& id,
                    const std::vector<std::string>& fields,
                    const std::string& mac)
    {
      if (!MacEqual(mac, Mac(RowText(table, fields))))
        throw RegistryError(Context() + " has been modified outside meshmark (table " + table +
                            ", row " + JsonText(nlohmann::json(id)) + "): refusing to use it");
      sum.Add(Term(table, mac));
      ++rows;
    };
    ForEachModel(
      [&](const ModelRow& m, const std::string& mac) { verify("models", m.name, Fields(m), mac); });
    ForEachLicensee([&](const LicenseeRow& l, const std::string& mac)
      { verify("licensees", l.name, Fields(l), mac); });
    ForEachCopy([&](const CopyRow& c, const std::string& mac)
      { verify("copies", c.model + "/" + c.licensee, Fields(c), mac); });
    ForEachReference([&](const ReferenceRow& r, const std::string& mac)
      { verify("reference_readings", r.model + "/" + r.method, Fields(r), mac); });
    return { rows, sum };
  }

  // A model's row inserted if new; refused if registered with another sha256.
  void EnsureModel(const ModelRow& model, std::int64_t& rows, SetSum& sum)
  {
    std::optional<ModelRow> existing;
    ForEachModel(
      [&](const ModelRow& m, const std::string&) { existing = m; }, "WHERE name = ?", model.name);
    if (!existing)
    {
      const std::string mac = Mac(RowText("models", Fields(model)));
      Statement s(db,
        "INSERT INTO models(name, sha256, bytes, vertices, faces, diagonal, area, shape, mac) "
        "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?)",
        Context());
      s.Bind(1, model.name)
        .Bind(2, model.sha256)
        .Bind(3, model.bytes)
        .Bind(4, model.vertices)
        .Bind(5, model.faces)
        .Bind(6, model.diagonal)
        .Bind(7, model.area)
        .Bind(8, model.shape)
        .Bind(9, mac)
        .Step();
      sum.Add(Term("models", mac));
      ++rows;
    }
    else if (existing->sha256 != model.sha256)
      throw RegistryError("model " + model.name +
                          " has changed since it was registered (its sha256 differs): give the "
                          "new version another name");
  }

  // The row an INSERT OR REPLACE is about to replace (found by its primary
  // key): its term out of the sum.
  void DropReplaced(const std::string& table,
    const std::string& where,
    const std::vector<std::string>& key,
    std::int64_t& rows,
    SetSum& sum)
  {
    Statement old(db, "SELECT mac FROM " + table + " WHERE " + where, Context());
    for (std::size_t i = 0; i < key.size(); ++i)
      old.Bind(static_cast<int>(i + 1), key[i]);
    if (old.Step())
    {
      sum.Add(Term(table, old.Text(0)), true);
      --rows;
    }
  }

  void InsertCopy(const CopyRow& given, std::int64_t& rows, SetSum& sum)
  {
    CopyRow copy = given;
    if (copy.key_fingerprint.empty())
      copy.key_fingerprint = fingerprint;
    DropReplaced("copies",
      "model = ? AND licensee = ? AND method = ? AND options = ?",
      { copy.model, copy.licensee, copy.method, copy.options },
      rows,
      sum);
    const std::string mac = Mac(RowText("copies", Fields(copy)));
    Statement s(db,
      "INSERT OR REPLACE INTO copies(model, licensee, method, options, strength, unreached_bits, "
      "codeword, output, output_sha256, record, record_sha256, key_fingerprint, created, mac) "
      "VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
      Context());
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
      .Bind(12, copy.key_fingerprint)
      .Bind(13, copy.created.empty() ? NowUtc() : copy.created)
      .Bind(14, mac)
      .Step();
    sum.Add(Term("copies", mac));
    ++rows;
  }

  void InsertLicensee(const LicenseeRow& row, std::int64_t& rows, SetSum& sum)
  {
    const std::string mac = Mac(RowText("licensees", Fields(row)));
    Statement s(db, "INSERT INTO licensees(name, codeword_index, mac) VALUES(?, ?, ?)", Context());
    s.Bind(1, row.name).Bind(2, row.codeword_index).Bind(3, mac).Step();
    sum.Add(Term("licensees", mac));
    ++rows;
  }

  void InsertReference(const ReferenceRow& given, std::int64_t& rows, SetSum& sum)
  {
    ReferenceRow r = given;
    if (r.key_fingerprint.empty())
      r.key_fingerprint = fingerprint;
    DropReplaced("reference_readings",
      "model = ? AND method = ? AND options = ? AND key_fingerprint = ?",
      { r.model, r.method, r.options, r.key_fingerprint },
      rows,
      sum);
    const std::string mac = Mac(RowText("reference_readings", Fields(r)));
    Statement s(db,
      "INSERT OR REPLACE INTO reference_readings(model, method, options, key_fingerprint, "
      "pattern, complement, mac) VALUES(?, ?, ?, ?, ?, ?, ?)",
      Context());
    s.Bind(1, r.model)
      .Bind(2, r.method)
      .Bind(3, r.options)
      .Bind(4, r.key_fingerprint)
      .Bind(5, ReadingText(r.pattern))
      .Bind(6, ReadingText(r.complement))
      .Bind(7, mac)
      .Step();
    sum.Add(Term("reference_readings", mac));
    ++rows;
  }

  // A fresh version-4 registry in an open, empty database: the schema,
  // meta and the first head (seq 1), in one transaction.
  void CreateSchema()
  {
    InTransaction(
      [&]
      {
        Exec(kSchema);
        SetMeta("schema_version", std::to_string(Registry::kSchemaVersion));
        SetMeta("key_fingerprint", fingerprint);
        SetMeta("created", NowUtc());
        AppendHead(HeadRow{}, 0, SetSum{});
      });
    head = pendingHead;
  }

  void OpenDatabase(const std::string& given, bool create, bool readonly = false)
  {
    path = given;
    file = RegistryFile(given, create);
    struct stat st;
    if (create && !readonly && ::lstat(file.c_str(), &st) != 0)
    {
      // A new registry is created 0600 whatever the umask (sqlite would
      // follow it), without following a link.
      const int fd =
        ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
      if (fd < 0)
      {
        const int err = errno;
        throw RegistryWriteError(
          "registry " + path + ": cannot create it (" + std::strerror(err) + ")");
      }
      (void)::fchmod(fd, 0600);
      ::close(fd);
    }
    const int flags =
      (readonly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE) | SQLITE_OPEN_NOFOLLOW;
    const int rc = sqlite3_open_v2(file.c_str(), &db, flags, nullptr);
    if (rc != SQLITE_OK)
      throw RegistryError(
        "cannot open the registry " + path + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
    Harden(db, Context());
  }
};

// ------------------------------------------------------------ opening

namespace
{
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
} // namespace

Registry::Registry(const std::string& path, const std::string& key, bool create)
  : P(new Impl)
{
  P->SetKey(key);
  P->OpenDatabase(path, create, !create);
  const std::string ctx = P->Context();
  const std::vector<SchemaObject> objects = SchemaObjects(P->db, ctx);
  if (objects.empty())
  {
    // An empty file opens as an empty database: only a job that issues
    // copies makes a registry (a trace or a listing must not write one).
    if (!create)
      throw RegistryError(path + " is empty: not a MeshMark registry");
    P->CreateSchema();
    return;
  }
  const std::string diff = SchemaDifference(objects);
  if (!diff.empty())
  {
    const std::string claimed = ClaimedVersion(P->db);
    if ((claimed == "1" || claimed == "2" || claimed == "3") && PlainOldSchema(objects))
      throw RegistryError(ctx + " has schema version " + claimed +
                          " (an older MeshMark's): upgrade it first with `meshmark registry "
                          "upgrade " +
                          path +
                          " --key-file KEY`, which checks what it can and says what it "
                          "could not verify");
    throw RegistryError(
      ctx + " does not have the registry's schema (" + diff + "): refusing to read or write it");
  }
  const auto version = P->Meta("schema_version");
  if (!version || *version != std::to_string(kSchemaVersion))
    throw RegistryError(ctx + ": bad schema version " +
                        JsonText(nlohmann::json(version.value_or(""))) + " for its schema");
  const auto fp = P->Meta("key_fingerprint");
  if (!fp || !MacEqual(*fp, P->fingerprint))
    throw RegistryError("registry " + path + " was made with another key");
  const HeadRow last = P->CheckedLastHead();
  {
    Statement count(P->db, "SELECT count(*), min(seq) FROM heads", ctx);
    count.Step();
    if (count.Int(0) != last.seq || count.Int(1) != 1)
      throw RegistryError(ctx + " has been modified outside meshmark (its history has gaps): "
                                "refusing to use it");
  }
  const auto [rows, sum] = P->CheckRows();
  if (rows != last.rows || sum.Hex() != last.sum)
    throw RegistryError(ctx +
                        " has been modified outside meshmark (rows added or removed): refusing "
                        "to use it");
  P->head = { last.seq, last.head };
  // A registry written to is its owner's alone (one made by an older
  // MeshMark was 0644), once it has proved to be one.
  struct stat st;
  if (create && ::stat(P->file.c_str(), &st) == 0 && st.st_uid == ::geteuid() &&
      (st.st_mode & 077) != 0)
    (void)::chmod(P->file.c_str(), 0600);
  // Names an older MeshMark let in that collide under today's rule.
  std::map<std::string, std::string> folded;
  P->ForEachLicensee(
    [&](const LicenseeRow& l, const std::string&)
    {
      std::string f;
      try
      {
        f = FoldLicenseeName(l.name);
      }
      catch (const std::invalid_argument&)
      {
        f = l.name;
      }
      auto [it, fresh] = folded.emplace(f, l.name);
      if (!fresh)
        P->warnings.push_back("licensees " + JsonText(nlohmann::json(it->second)) + " and " +
                              JsonText(nlohmann::json(l.name)) +
                              " are one name under the name rule (Unicode normalisation and case "
                              "folding); no new name may collide with them");
    });
}

Registry::~Registry() = default;

const std::string& Registry::Path() const
{
  return P->path;
}

const std::string& Registry::KeyFingerprint() const
{
  return P->fingerprint;
}

RegistryHead Registry::Head() const
{
  return P->head;
}

const std::vector<std::string>& Registry::Warnings() const
{
  return P->warnings;
}

void Registry::CheckDescendsFrom(const RegistryHead& expected) const
{
  const std::string ctx = P->Context();
  if (P->head.seq < expected.seq)
    throw RegistryError(ctx + " is older than the expected head: its last commit is number " +
                        std::to_string(P->head.seq) + ", the expected head's " +
                        std::to_string(expected.seq) +
                        " (an earlier copy of the file put back?): refusing to use it");
  const auto at = P->HeadAt(expected.seq);
  if (!at || !MacEqual(at->head, expected.digest))
    throw RegistryError(ctx + " does not hold the expected head " + expected.Text() +
                        ": its history differs (another registry, a copy that diverged, or a "
                        "key rotation since that head was published): refusing to use it");
  // The chain from there to the last head.
  Statement s(P->db, "SELECT seq, rows, sum, head FROM heads WHERE seq >= ? ORDER BY seq", ctx);
  s.Bind(1, expected.seq);
  std::string previous;
  std::int64_t want = expected.seq;
  bool first = true;
  while (s.Step())
  {
    const HeadRow h{ s.Int(0), s.Int(1), s.Text(2), s.Text(3) };
    if (h.seq != want)
      throw RegistryError(ctx + "'s history has a gap after commit " + std::to_string(want - 1));
    if (!first && !MacEqual(h.head, P->HeadMac(h.seq, h.rows, h.sum, previous)))
      throw RegistryError(
        ctx + "'s history does not authenticate at commit " + std::to_string(h.seq));
    previous = h.head;
    first = false;
    ++want;
  }
  if (want - 1 != P->head.seq)
    throw RegistryError(ctx + "'s history does not reach its last head");
}

std::vector<LicenseeRow> Registry::AddLicensees(const std::vector<std::string>& names)
{
  std::map<std::string, std::int64_t> have;
  std::map<std::string, std::string> folded; // folded -> registered spelling
  std::int64_t next = 0;
  P->ForEachLicensee(
    [&](const LicenseeRow& l, const std::string&)
    {
      have[l.name] = l.codeword_index;
      try
      {
        folded.emplace(FoldLicenseeName(l.name), l.name);
      }
      catch (const std::invalid_argument&)
      {
      }
      next = std::max(next, l.codeword_index + 1);
    });
  std::vector<LicenseeRow> added;
  for (const auto& n : names)
  {
    if (have.count(n))
      continue;
    const std::string f = FoldLicenseeName(n);
    auto it = folded.find(f);
    if (it != folded.end())
      throw std::invalid_argument("licensee " + JsonText(nlohmann::json(n)) + " is " +
                                  JsonText(nlohmann::json(it->second)) +
                                  ", registered already (names are compared after Unicode "
                                  "normalisation and case folding): use that spelling");
    folded.emplace(f, n);
    added.push_back({ n, next++ });
    have[n] = added.back().codeword_index;
  }
  if (!added.empty())
    P->Commit(
      [&](std::int64_t& rows, SetSum& sum)
      {
        for (const auto& row : added)
          P->InsertLicensee(row, rows, sum);
      });
  return Licensees();
}

std::optional<ModelRow> Registry::FindModel(const std::string& name) const
{
  std::optional<ModelRow> out;
  P->ForEachModel([&](const ModelRow& m, const std::string&) { out = m; }, "WHERE name = ?", name);
  return out;
}

std::optional<CopyRow> Registry::FindCopy(const std::string& model,
  const std::string& licensee,
  const std::string& method,
  const std::string& options) const
{
  std::optional<CopyRow> out;
  P->ForEachCopy([&](const CopyRow& c, const std::string&) { out = c; },
    "WHERE model = ? AND licensee = ? AND method = ? AND options = ?",
    { model, licensee, method, options });
  return out;
}

void Registry::RecordCopy(const ModelRow& model, const CopyRow& copy)
{
  RecordCopies(model, { copy });
}

void Registry::RecordCopies(const ModelRow& model, const std::vector<CopyRow>& copies)
{
  P->Commit(
    [&](std::int64_t& rows, SetSum& sum)
    {
      P->EnsureModel(model, rows, sum);
      for (const auto& c : copies)
        P->InsertCopy(c, rows, sum);
    });
}

void Registry::RecordReference(const ModelRow& model, const ReferenceRow& r)
{
  P->Commit(
    [&](std::int64_t& rows, SetSum& sum)
    {
      P->EnsureModel(model, rows, sum);
      P->InsertReference(r, rows, sum);
    });
}

std::optional<ReferenceRow> Registry::FindReference(const std::string& model,
  const std::string& method,
  const std::string& options,
  const std::string& key_fingerprint) const
{
  std::optional<ReferenceRow> out;
  P->ForEachReference([&](const ReferenceRow& r, const std::string&) { out = r; },
    "WHERE model = ? AND method = ? AND options = ? AND key_fingerprint = ?",
    { model, method, options, key_fingerprint.empty() ? P->fingerprint : key_fingerprint });
  return out;
}

std::vector<ReferenceRow> Registry::References() const
{
  std::vector<ReferenceRow> out;
  P->ForEachReference([&](const ReferenceRow& r, const std::string&) { out.push_back(r); });
  return out;
}

std::vector<ModelRow> Registry::Models() const
{
  std::vector<ModelRow> out;
  P->ForEachModel([&](const ModelRow& m, const std::string&) { out.push_back(m); });
  return out;
}

std::vector<LicenseeRow> Registry::Licensees() const
{
  std::vector<LicenseeRow> out;
  P->ForEachLicensee([&](const LicenseeRow& l, const std::string&) { out.push_back(l); });
  return out;
}

std::vector<CopyRow> Registry::Copies() const
{
  std::vector<CopyRow> out;
  P->ForEachCopy([&](const CopyRow& c, const std::string&) { out.push_back(c); });
  return out;
}

// ------------------------------------------------------------ JSON

void to_json(nlohmann::json& j, const ReferenceRow& r)
{
  // Non-finite values as null (nlohmann writes NaN as null too).
  j = { { "model", r.model },
    { "method", r.method },
    { "options", r.options },
    { "key_fingerprint", r.key_fingerprint },
    { "pattern", nlohmann::json::parse(ReadingText(r.pattern)) },
    { "complement", nlohmann::json::parse(ReadingText(r.complement)) } };
}

void from_json(const nlohmann::json& j, ReferenceRow& r)
{
  j.at("model").get_to(r.model);
  j.at("method").get_to(r.method);
  j.at("options").get_to(r.options);
  r.key_fingerprint = j.value("key_fingerprint", "");
  r.pattern = ParseReading(j.at("pattern").dump());
  r.complement = ParseReading(j.at("complement").dump());
}

namespace
{
// A stored JSON column as a value (null if it does not parse).
nlohmann::json Stored(const std::string& text)
{
  nlohmann::json j = ParseJsonBounded(text);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}
} // namespace

nlohmann::json Registry::Export() const
{
  using nlohmann::json;
  json models = json::array(), licensees = json::array(), copies = json::array();
  for (const auto& m : Models())
  {
    json row = m;
    row["shape"] = Stored(m.shape);
    models.push_back(row);
  }
  for (const auto& l : Licensees())
    licensees.push_back({ { "name", l.name }, { "codeword_index", l.codeword_index } });
  for (const auto& c : Copies())
  {
    json row = c;
    row["options"] = Stored(c.options);
    copies.push_back(row);
  }
  json references = json::array();
  for (const auto& r : References())
  {
    json row = r;
    row["options"] = Stored(r.options);
    references.push_back(row);
  }
  return { { "schema_version", kSchemaVersion },
    { "key_fingerprint", P->fingerprint },
    { "models", models },
    { "licensees", licensees },
    { "copies", copies },
    { "reference_readings", references } };
}

std::string Registry::StoredKeyFingerprint(const std::string& path)
{
  Impl impl;
  impl.OpenDatabase(path, false, true);
  const auto objects = SchemaObjects(impl.db, impl.Context());
  if (objects.empty())
    throw RegistryError(path + " is empty: not a MeshMark registry");
  if (!PlainOldSchema(objects) && !SchemaDifference(objects).empty())
    throw RegistryError(
      impl.Context() + " does not have the registry's schema: refusing to read it");
  return impl.Meta("key_fingerprint").value_or("");
}

// ------------------------------------------------------- upgrade, rotation

namespace
{
// The rows of an older registry (version 1 to 3), read without trusting
// its schema beyond the plain tables.
struct OldRows
{
  std::vector<std::pair<ModelRow, std::string>> models;
  std::vector<std::pair<LicenseeRow, std::string>> licensees;
  std::vector<std::pair<CopyRow, std::string>> copies;
  std::vector<std::pair<ReferenceRow, std::string>> references;
};

bool HasColumn(sqlite3* db, const std::string& table, const std::string& column)
{
  Statement s(db, "SELECT name FROM pragma_table_info(?)", "registry");
  s.Bind(1, table);
  while (s.Step())
    if (s.Text(0) == column)
      return true;
  return false;
}

bool HasTable(const std::vector<SchemaObject>& objects, const std::string& table)
{
  for (const auto& o : objects)
    if (o[0] == "table" && o[1] == table)
      return true;
  return false;
}

OldRows ReadOldRows(sqlite3* db, bool macs, bool references, const std::string& ctx)
{
  OldRows out;
  auto col = [&](const std::string& table, const std::string& c, const std::string& fallback)
  { return HasColumn(db, table, c) ? c : fallback; };
  {
    Statement s(db,
      "SELECT name, sha256, bytes, vertices, faces, " + col("models", "diagonal", "0") + ", " +
        col("models", "area", "0") + ", " + col("models", "shape", "'[]'") + ", " +
        col("models", "mac", "''") + " FROM models ORDER BY name",
      ctx);
    while (s.Step())
      out.models.push_back(
        { ModelRow{
            s.Text(0), s.Text(1), s.Int(2), s.Int(3), s.Int(4), s.Real(5), s.Real(6), s.Text(7) },
          s.Text(8) });
  }
  {
    Statement s(db,
      "SELECT name, codeword_index, " + col("licensees", "mac", "''") +
        " FROM licensees ORDER BY name",
      ctx);
    while (s.Step())
      out.licensees.push_back({ LicenseeRow{ s.Text(0), s.Int(1) }, s.Text(2) });
  }
  {
    Statement s(db,
      "SELECT model, licensee, method, options, strength, " + col("copies", "unreached_bits", "0") +
        ", codeword, output, output_sha256, " + col("copies", "record", "''") + ", " +
        col("copies", "record_sha256", "''") + ", created, " + col("copies", "mac", "''") +
        " FROM copies ORDER BY model, licensee, method, options",
      ctx);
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
      out.copies.push_back({ c, s.Text(12) });
    }
  }
  if (references)
  {
    Statement s(db,
      "SELECT model, method, options, pattern, complement, mac FROM reference_readings ORDER BY "
      "model, method, options",
      ctx);
    while (s.Step())
    {
      ReferenceRow r;
      r.model = s.Text(0);
      r.method = s.Text(1);
      r.options = s.Text(2);
      r.pattern = ParseReading(s.Text(3));
      r.complement = ParseReading(s.Text(4));
      out.references.push_back({ r, s.Text(5) });
    }
  }
  (void)macs;
  return out;
}

// A new version-4 registry at a temporary name beside path, filled by
// fill(impl, rows, sum) in one transaction, then renamed over path (the
// old file kept as backup, if given). Returns the new head.
RegistryHead Rewrite(const std::string& path,
  const std::string& key,
  const std::string& backup,
  const std::function<void(Registry::Impl&, std::int64_t&, SetSum&)>& fill,
  const std::function<void(Registry::Impl&)>& history = {})
{
  const std::string tmp = TempFileName(RealLocation(path));
  RegistryHead head;
  try
  {
    Registry::Impl impl;
    impl.SetKey(key);
    impl.OpenDatabase(tmp, true);
    impl.CreateSchema();
    if (history)
      impl.InTransaction([&] { history(impl); });
    impl.Commit([&](std::int64_t& rows, SetSum& sum) { fill(impl, rows, sum); });
    head = impl.head;
  }
  catch (...)
  {
    ::unlink(tmp.c_str());
    ::unlink((tmp + "-journal").c_str());
    throw;
  }
  if (!backup.empty() && ::link(path.c_str(), backup.c_str()) != 0 && errno != EEXIST)
  {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw RegistryWriteError("registry " + path + ": cannot keep the old file as " + backup + " (" +
                             std::strerror(err) + ")");
  }
  if (std::rename(tmp.c_str(), RealLocation(path).c_str()) != 0)
  {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw RegistryWriteError(
      "registry " + path + ": cannot put the new file in place (" + std::strerror(err) + ")");
  }
  return head;
}
} // namespace

UpgradeReport Registry::Upgrade(const std::string& path, const std::string& key)
{
  UpgradeReport report;
  OldRows rows;
  {
    Impl old;
    old.SetKey(key);
    old.OpenDatabase(path, false, true);
    const std::string ctx = old.Context();
    const auto objects = SchemaObjects(old.db, ctx);
    if (objects.empty())
      throw RegistryError(path + " is empty: not a MeshMark registry");
    if (SchemaDifference(objects).empty())
      throw RegistryError(
        ctx + " is version " + std::to_string(kSchemaVersion) + " already: nothing to upgrade");
    if (!PlainOldSchema(objects))
      throw RegistryError(ctx + " does not have an older registry's schema (" +
                          SchemaDifference(objects) + "): refusing to read it");
    const std::string claimed = ClaimedVersion(old.db);
    if (claimed != "1" && claimed != "2" && claimed != "3")
      throw RegistryError(ctx + ": bad schema version " + JsonText(nlohmann::json(claimed)));
    report.from_version = claimed[0] - '0';
    const bool macs = HasColumn(old.db, "copies", "mac");
    const bool refs = HasTable(objects, "reference_readings");
    if (report.from_version == 1 && macs)
      throw RegistryError(ctx + " says it is version 1 but its rows carry MACs, which version 1 "
                                "never had: it was edited (a downgrade hides edited rows from "
                                "their MACs); refusing to upgrade it");
    if (report.from_version >= 2 && !macs)
      throw RegistryError(ctx + " says it is version " + claimed +
                          " but its rows carry no MACs: refusing to upgrade it");
    if (report.from_version == 3 && !refs)
      throw RegistryError(ctx + " says it is version 3 but has no reference readings' table");
    rows = ReadOldRows(old.db, macs, refs, ctx);
    const std::size_t n =
      rows.models.size() + rows.licensees.size() + rows.copies.size() + rows.references.size();
    report.rows = n;
    if (report.from_version >= 2)
    {
      // Every row's MAC and the digest of version 2 and 3 (the row count
      // and every MAC in key order), under this key.
      const auto fp = old.Meta("key_fingerprint");
      if (!fp || !MacEqual(*fp, old.fingerprint))
        throw RegistryError("registry " + path + " was made with another key");
      std::string all;
      auto verify = [&](const std::string& table,
                      const std::string& id,
                      const std::vector<std::string>& fields,
                      const std::string& mac)
      {
        if (!MacEqual(mac, old.Mac(RowText(table, fields))))
          throw RegistryError(ctx + " has been modified outside meshmark (table " + table +
                              ", row " + JsonText(nlohmann::json(id)) +
                              "): refusing to upgrade it");
        all += mac;
      };
      for (const auto& m : rows.models)
        verify("models", m.first.name, Fields(m.first), m.second);
      for (const auto& l : rows.licensees)
        verify("licensees", l.first.name, Fields(l.first), l.second);
      for (const auto& c : rows.copies)
        verify("copies", c.first.model + "/" + c.first.licensee, FieldsV3(c.first), c.second);
      for (const auto& r : rows.references)
        verify(
          "reference_readings", r.first.model + "/" + r.first.method, FieldsV3(r.first), r.second);
      const auto digest = old.Meta("digest");
      if (!digest ||
          !MacEqual(*digest, KeyedMac(key, "registry-digest", std::to_string(n) + ":" + all)))
        throw RegistryError(ctx + " has been modified outside meshmark (rows added or removed): "
                                  "refusing to upgrade it");
      report.verified = true;
    }
  }
  report.backup = path + ".v" + std::to_string(report.from_version) + ".bak";
  report.head = Rewrite(path,
    key,
    report.backup,
    [&](Impl& impl, std::int64_t& count, SetSum& sum)
    {
      for (const auto& m : rows.models)
        impl.EnsureModel(m.first, count, sum);
      for (const auto& l : rows.licensees)
        impl.InsertLicensee(l.first, count, sum);
      for (const auto& c : rows.copies)
        impl.InsertCopy(c.first, count, sum);
      for (const auto& r : rows.references)
        impl.InsertReference(r.first, count, sum);
    });
  const std::string counts = std::to_string(rows.models.size()) + " models, " +
                             std::to_string(rows.licensees.size()) + " licensees, " +
                             std::to_string(rows.copies.size()) + " copies, " +
                             std::to_string(rows.references.size()) + " reference readings";
  report.text =
    report.verified
      ? "every row (" + counts +
          ") and the set of rows authenticated under the key before the "
          "upgrade"
      : "none of its rows (" + counts +
          ") could be verified: version 1 registries carry no MACs, so from now on the key "
          "vouches for rows it never saw; compare them (meshmark registry export) with what you "
          "issued before relying on them";
  return report;
}

RegistryHead Registry::Rotate(const std::string& path,
  const std::string& old_key,
  const std::string& new_key)
{
  std::vector<ModelRow> models;
  std::vector<LicenseeRow> licensees;
  std::vector<CopyRow> copies;
  std::vector<ReferenceRow> references;
  std::vector<HeadRow> history;
  std::string created;
  {
    Registry old(path, old_key, false); // every row, the head and the schema checked
    if (MacEqual(old.KeyFingerprint(), meshmark::KeyFingerprint(new_key)))
      throw RegistryError("the new key is the registry's key already");
    models = old.Models();
    licensees = old.Licensees();
    copies = old.Copies();
    references = old.References();
    created = old.P->Meta("created").value_or("");
    Statement s(old.P->db, "SELECT seq, rows, sum, head FROM heads ORDER BY seq", old.P->Context());
    while (s.Step())
      history.push_back({ s.Int(0), s.Int(1), s.Text(2), s.Text(3) });
  }
  const std::string backup = path + ".before-rotation." + std::to_string(history.size()) + ".bak";
  return Rewrite(
    path,
    new_key,
    backup,
    [&](Impl& impl, std::int64_t& rows, SetSum& sum)
    {
      for (const auto& m : models)
        impl.EnsureModel(m, rows, sum);
      for (const auto& l : licensees)
        impl.InsertLicensee(l, rows, sum);
      for (const auto& c : copies)
        impl.InsertCopy(c, rows, sum); // their key fingerprints kept
      for (const auto& r : references)
        impl.InsertReference(r, rows, sum);
    },
    [&](Impl& impl)
    {
      // The old history, signed again under the new key (its digests
      // change), so that the sequence numbers go on.
      impl.Exec("DELETE FROM heads");
      std::string previous;
      for (const auto& h : history)
      {
        SetSum s;
        HeadRow row{ h.seq, 0, s.Hex(), "" };
        row.head = impl.HeadMac(row.seq, row.rows, row.sum, previous);
        Statement ins(
          impl.db, "INSERT INTO heads(seq, rows, sum, head) VALUES(?, ?, ?, ?)", impl.Context());
        ins.Bind(1, row.seq).Bind(2, row.rows).Bind(3, row.sum).Bind(4, row.head).Step();
        previous = row.head;
      }
      if (!created.empty())
        impl.SetMeta("created", created);
      impl.SetMeta("rotated_at", std::to_string(history.size() + 1));
    });
}
} // namespace meshmark
