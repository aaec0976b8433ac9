// SPDX-License-Identifier: GPL-3.0-or-later
// The registry as evidence (batch/registry.h), the licensee name rule
// (batch/licensee_names.h), the output and input policies
// (file_policy.h), bounded JSON and temporary names: what the CLI cases
// registry_* and batch_* check through the command, here one piece at a time.
#include "crypto/keyed_prf.h"
#include "formats/file_policy.h"
#include "formats/safe_output.h"
#include "formats/text.h"
#include "licensee_names.h"
#include "registry.h"

#include <gtest/gtest.h>

#include <climits>
#include <cstdlib>
#include <fstream>
#include <sqlite3.h>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace
{
using namespace meshmark;

class TempDir
{
public:
  TempDir()
  {
    char t[] = "/tmp/mm-registry-XXXXXX";
    Path = ::mkdtemp(t);
  }
  ~TempDir() { std::system(("rm -rf '" + Path + "'").c_str()); }
  std::string Path;
};

ModelRow Model(const std::string& name)
{
  return ModelRow{ name, std::string(64, 'a'), 100, 10, 16, 1.5, 0.25, "[0.1,0.2,0.7,0.3]" };
}

CopyRow Copy(const std::string& model, const std::string& licensee, const std::string& codeword)
{
  CopyRow c;
  c.model = model;
  c.licensee = licensee;
  c.method = "cho-mean";
  c.options = R"({"bits":"64","ecc":"false"})";
  c.strength = 0.02;
  c.codeword = codeword;
  c.output = model + "/" + licensee + ".off";
  c.output_sha256 = std::string(64, 'b');
  return c;
}

void Sql(const std::string& file, const std::string& sql)
{
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string why = err ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  ASSERT_EQ(rc, SQLITE_OK) << why;
}

TEST(Registry, CommitsAppendHeadsAndReopen)
{
  TempDir d;
  const std::string f = d.Path + "/r.sqlite";
  RegistryHead first, last;
  {
    Registry r(f, "k", true);
    first = r.Head();
    EXPECT_EQ(first.seq, 1);
    r.AddLicensees({ "ann", "ben" });
    r.RecordCopy(Model("m.off"), Copy("m.off", "ann", "00ff"));
    r.RecordCopy(Model("m.off"), Copy("m.off", "ben", "ff00"));
    // A copy made again replaces its row: one term out, one in.
    r.RecordCopy(Model("m.off"), Copy("m.off", "ben", "f0f0"));
    last = r.Head();
    EXPECT_EQ(last.seq, 5);
  }
  Registry again(f, "k", false);
  EXPECT_EQ(again.Head().Text(), last.Text());
  ASSERT_EQ(again.Copies().size(), 2u);
  EXPECT_EQ(
    again.FindCopy("m.off", "ben", "cho-mean", R"({"bits":"64","ecc":"false"})")->codeword, "f0f0");
  EXPECT_EQ(again.Copies()[0].key_fingerprint, again.KeyFingerprint());
  again.CheckDescendsFrom(first);
  again.CheckDescendsFrom(last);
  RegistryHead later = last;
  later.seq += 1;
  EXPECT_THROW(again.CheckDescendsFrom(later), RegistryError);
  RegistryHead other = first;
  other.digest = std::string(64, '0');
  EXPECT_THROW(again.CheckDescendsFrom(other), RegistryError);
  EXPECT_THROW(Registry(f, "another key", false), RegistryError);
}

TEST(Registry, EveryKindOfEditIsRefused)
{
  TempDir d;
  const std::string f = d.Path + "/r.sqlite";
  {
    Registry r(f, "k", true);
    r.AddLicensees({ "ann", "ben" });
    r.RecordCopy(Model("m.off"), Copy("m.off", "ann", "00ff"));
    r.RecordCopy(Model("m.off"), Copy("m.off", "ben", "ff00"));
  }
  const std::vector<std::string> edits = {
    "UPDATE copies SET codeword = 'ff00' WHERE licensee = 'ann'",
    "DELETE FROM copies WHERE licensee = 'ben'",
    "DELETE FROM licensees WHERE name = 'ann'",
    // A row of one registry swapped for its MAC'd twin of another table.
    "INSERT INTO licensees(name, codeword_index, mac) SELECT 'eve', 9, mac FROM licensees LIMIT 1",
    "UPDATE meta SET value = '1' WHERE name = 'schema_version'",
    "UPDATE meta SET value = ' 4' WHERE name = 'schema_version'",
    "DELETE FROM heads WHERE seq = (SELECT max(seq) FROM heads)",
    "UPDATE heads SET seq = seq + 100 WHERE seq = 1",
    "CREATE TRIGGER t AFTER INSERT ON copies BEGIN DELETE FROM copies; END",
    "CREATE VIEW v AS SELECT 1",
    "CREATE INDEX i ON copies(codeword)",
  };
  for (const auto& e : edits)
  {
    const std::string g = d.Path + "/edited.sqlite";
    std::system(("cp '" + f + "' '" + g + "'").c_str());
    Sql(g, e);
    EXPECT_THROW(Registry(g, "k", false), RegistryError) << e;
    EXPECT_THROW(Registry(g, "k", true), RegistryError) << e;
  }
}

TEST(Registry, CreatedOwnerOnlyAndNeverThroughALink)
{
  TempDir d;
  const mode_t old = ::umask(0);
  {
    Registry r(d.Path + "/r.sqlite", "k", true);
  }
  ::umask(old);
  struct stat st;
  ASSERT_EQ(::stat((d.Path + "/r.sqlite").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::symlink("r.sqlite", (d.Path + "/link.sqlite").c_str()), 0);
  EXPECT_THROW(Registry(d.Path + "/link.sqlite", "k", false), RegistryError);
  EXPECT_THROW(Registry(d.Path + "/link.sqlite", "k", true), RegistryError);
  // A URI-like name is a file of that name.
  const std::string uri = d.Path + "/file:x.sqlite?mode=memory";
  {
    Registry r(uri, "k", true);
    r.AddLicensees({ "ann" });
  }
  EXPECT_EQ(::stat(uri.c_str(), &st), 0);
  EXPECT_EQ(Registry(uri, "k", false).Licensees().size(), 1u);
}

TEST(Registry, RotationKeepsTheIssuingKeys)
{
  TempDir d;
  const std::string f = d.Path + "/r.sqlite";
  {
    Registry r(f, "old", true);
    r.AddLicensees({ "ann" });
    r.RecordCopy(Model("m.off"), Copy("m.off", "ann", "00ff"));
  }
  const RegistryHead h = Registry::Rotate(f, "old", "new");
  EXPECT_THROW(Registry(f, "old", false), RegistryError);
  Registry r(f, "new", true);
  EXPECT_EQ(r.Head().Text(), h.Text());
  EXPECT_EQ(r.Copies().at(0).key_fingerprint, KeyFingerprint("old"));
  r.AddLicensees({ "ben" });
  r.RecordCopy(Model("m.off"), Copy("m.off", "ben", "ff00"));
  EXPECT_EQ(
    r.FindCopy("m.off", "ben", "cho-mean", R"({"bits":"64","ecc":"false"})")->key_fingerprint,
    KeyFingerprint("new"));
}

TEST(LicenseeNames, FoldedAfterNormalisationAndCase)
{
  EXPECT_EQ(FoldLicenseeName("caf\xc3\xa9"), FoldLicenseeName("cafe\xcc\x81"));
  EXPECT_EQ(FoldLicenseeName("\xc3\x89"
                             "cole"),
    FoldLicenseeName("\xc3\xa9"
                     "cole"));
  EXPECT_EQ(FoldLicenseeName("ACME"), FoldLicenseeName("acme"));
  EXPECT_EQ(FoldLicenseeName("Stra\xc3\x9f"
                             "e"),
    FoldLicenseeName("STRASSE"));
  EXPECT_NE(FoldLicenseeName("acme"), FoldLicenseeName("acne"));
}

TEST(LicenseeNames, LookAlikesRefused)
{
  for (const std::string bad : { "acme ",
         " acme",
         "acme\xc2\xa0",
         "ac\xe2\x80\x8bme",
         "a\xc2\x85"
         "b",
         "a\x01"
         "b",
         "a\xe2\x80\xa8"
         "b",
         "ac\xc2\xad"
         "me",
         "\xe3\x85\xa4"
         "acme",
         "a\xef\xbb\xbf"
         "b",
         "a\xee\x80\x80"
         "b",
         "a/b",
         "..",
         ".hidden",
         "",
         "\xff" })
    EXPECT_THROW(CheckLicenseeName(bad), std::invalid_argument) << bad;
  for (const std::string good : { "acme", "Zo\xc3\xab Ltd", "\xe6\x9d\xb1\xe4\xba\xac", "a.b-c_d" })
    EXPECT_NO_THROW(CheckLicenseeName(good)) << good;
}

TEST(LicenseeNames, RegistryRefusesACollidingNewName)
{
  TempDir d;
  Registry r(d.Path + "/r.sqlite", "k", true);
  r.AddLicensees({ "caf\xc3\xa9" });
  EXPECT_THROW(r.AddLicensees({ "CAFE\xcc\x81" }), std::invalid_argument);
  EXPECT_EQ(r.AddLicensees({ "caf\xc3\xa9", "globex" }).size(), 2u);
}

TEST(FilePolicy, OutputsAreRegularFilesAndNotInputs)
{
  TempDir d;
  const std::string fifo = d.Path + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(CheckOutputFile(fifo), FilePolicyError);
  EXPECT_THROW(CheckOutputFile("/dev/null"), FilePolicyError);
  EXPECT_THROW(CheckOutputFile(d.Path), FilePolicyError);
  {
    RunFiles run;
    std::ofstream(d.Path + "/in.off") << "OFF\n";
    DeclareInputFile(d.Path + "/in.off", "the input");
    EXPECT_THROW(CheckOutputFile(d.Path + "/./in.off"), FilePolicyError);
    ASSERT_EQ(::link((d.Path + "/in.off").c_str(), (d.Path + "/hard.off").c_str()), 0);
    EXPECT_THROW(CheckOutputFile(d.Path + "/hard.off"), FilePolicyError);
    CheckOutputFile(d.Path + "/out.vtp", "the output");
    CheckOutputFile(d.Path + "/out.vtp", "the output"); // the same output again
    EXPECT_THROW(CheckOutputFile(d.Path + "/../" + d.Path.substr(5) + "/out.vtp", "--inspect"),
      FilePolicyError);
  }
  // Outside a scope, only the first rule.
  CheckOutputFile(d.Path + "/in.off");
}

TEST(FilePolicy, ConfinedOutputsAndContainedInputs)
{
  TempDir d;
  ASSERT_EQ(::mkdir((d.Path + "/out").c_str(), 0700), 0);
  ASSERT_EQ(::mkdir((d.Path + "/elsewhere").c_str(), 0700), 0);
  ASSERT_EQ(::symlink("../elsewhere", (d.Path + "/out/link").c_str()), 0);
  RunFiles run;
  run.ConfineOutputsTo(d.Path + "/out");
  CheckOutputFile(d.Path + "/out/new/deeper/x.off");
  EXPECT_THROW(CheckOutputFile(d.Path + "/out/link/x.off"), FilePolicyError);
  EXPECT_THROW(CheckOutputFile(d.Path + "/x.off"), FilePolicyError);
  std::ofstream(d.Path + "/elsewhere/m.off") << "OFF\n";
  EXPECT_THROW(
    CheckInputFile(d.Path + "/out/link/m.off", d.Path + "/out", "the model"), FilePolicyError);
  EXPECT_NO_THROW(CheckInputFile(d.Path + "/elsewhere/m.off", d.Path, "the model"));
  EXPECT_THROW(CheckInputFile(d.Path + "/nothing.off", d.Path, "the model"), FilePolicyError);
}

TEST(TempNames, FitNameMaxWhateverTheName)
{
  const std::string longName(250, 'n');
  const std::string t = TempFileName("/tmp/" + longName);
  EXPECT_LE(t.size() - 5, static_cast<std::size_t>(NAME_MAX));
  const std::string other = TempFileName("/tmp/" + std::string(249, 'n') + "m");
  // Two long names that share their start get prefixes of their own.
  EXPECT_NE(t.substr(5, t.find(".mmtmp-") - 5), other.substr(5, other.find(".mmtmp-") - 5));
  EXPECT_LE(other.size() - 5, static_cast<std::size_t>(NAME_MAX));
  const std::string shortName = TempFileName("/tmp/m.vtp");
  EXPECT_EQ(shortName.rfind("/tmp/.m.vtp.mmtmp-", 0), 0u);
}

TEST(BoundedJson, DepthMeasuredWithoutParsing)
{
  EXPECT_EQ(JsonNestingDepth("{\"a\": [1, {\"b\": \"[[[\"}]}"), 3u);
  EXPECT_EQ(JsonNestingDepth("\"\\\"[[[\""), 0u);
  const std::string deep(100000, '[');
  EXPECT_EQ(JsonNestingDepth(deep), kMaxJsonDepth + 1);
  std::string why;
  EXPECT_TRUE(
    ParseJsonBounded(deep + std::string(100000, ']'), kMaxJsonDepth, &why).is_discarded());
  EXPECT_NE(why.find("nested deeper"), std::string::npos);
  EXPECT_EQ(ParseJsonBounded("{\"a\": [1, 2]}")["a"][1], 2);
  EXPECT_TRUE(ParseJsonBounded("{\"a\": ").is_discarded());
}
} // namespace
