// SPDX-License-Identifier: GPL-3.0-or-later
// The registry: opening and checking it, commits, lookups, export
// (the storage: registry_store.h; upgrades and rotation:
// registry_upgrade.cpp).
#include "registry_store.h"

#include "formats/file_policy.h"
#include "formats/text.h"
#include "licensee_names.h"

#include <nlohmann/json.hpp>

#include <map>
#include <set>
#include <sys/stat.h>
#include <unistd.h>

namespace meshmark
{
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
} // namespace meshmark
