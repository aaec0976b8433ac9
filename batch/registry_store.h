// SPDX-License-Identifier: GPL-3.0-or-later
// The registry's storage (not installed): the SQLite statements, the rows'
// authenticated text, the multiset sum and the heads, the schema and its
// check, and Registry::Impl, shared by registry.cpp (opening, commits,
// lookups) and registry_upgrade.cpp (upgrades from older versions, key
// rotation).
#pragma once

#include "registry.h"

#include "crypto/keyed_prf.h"
#include "formats/text.h"

#include <sqlite3.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace meshmark
{
namespace registry_detail
{
// SQLite's result codes that mean the file could not be written (rather
// than a file that is not a usable registry).
bool WriteFailure(int rc);
// Throws RegistryWriteError for a write failure, else RegistryError.
[[noreturn]] void Fail(sqlite3* db, int rc, const std::string& context);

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

// An object of the schema: type, name, table, SQL text.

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

struct HeadRow
{
  std::int64_t seq = 0, rows = 0;
  std::string sum, head;
};

// Doubles in MACs and exports: exact (17 significant digits).
std::string Num(double v);
// The authenticated text of a row: its table and fields, each
// length-prefixed so that no two rows share a text.
std::string RowText(const std::string& table, const std::vector<std::string>& fields);
std::vector<std::string> Fields(const ModelRow& m);
std::vector<std::string> Fields(const LicenseeRow& l);
std::vector<std::string> Fields(const CopyRow& c);
std::vector<std::string> Fields(const ReferenceRow& r);
// Version 3's fields (no key fingerprint): the upgrade checks them.
std::vector<std::string> FieldsV3(const CopyRow& c);
std::vector<std::string> FieldsV3(const ReferenceRow& r);
// A reading as JSON text: exact doubles, non-finite values as null; back.
std::string ReadingText(const std::vector<double>& v);
std::vector<double> ParseReading(const std::string& text);
std::string NowUtc();

// An object of the schema: type, name, table, SQL text.
using SchemaObject = std::array<std::string, 4>;

// Version 4's schema, object by object: what sqlite_master must hold.
extern const char* kSchema;
std::vector<SchemaObject> SchemaObjects(sqlite3* db, const std::string& context);
// The connection's defences, before anything of the file is read.
void Harden(sqlite3* db, const std::string& context);
const std::vector<SchemaObject>& ExpectedSchema();
// What differs between the file's schema and version 4's, for a person;
// "" when they are the same.
std::string SchemaDifference(const std::vector<SchemaObject>& have);
bool IsHex64(const std::string& s);
// The path given, checked and made absolute (its folder resolved; the
// name kept, so that a final link is not followed): never an SQLite URI.
std::string RegistryFile(const std::string& path, bool create);
// The version an unexpected schema's meta claims, read without trusting
// anything else of it ("" when there is none).
std::string ClaimedVersion(sqlite3* db);
// Whether every object is a table of an older registry or an index SQLite
// makes for a key (nothing a person or an attacker added).
bool PlainOldSchema(const std::vector<SchemaObject>& objects);
} // namespace registry_detail

using namespace registry_detail; // the internal header's own helpers, in Registry::Impl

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
} // namespace meshmark
