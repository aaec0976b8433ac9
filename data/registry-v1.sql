-- A MeshMark registry of schema version 1 (before row MACs, shape
-- descriptors and record columns), for the upgrade test
-- (tests/cli/registry.sh, case registry_no_downgrade).
CREATE TABLE meta(name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE models(name TEXT PRIMARY KEY, sha256 TEXT NOT NULL,
  bytes INTEGER NOT NULL, vertices INTEGER NOT NULL, faces INTEGER NOT NULL);
CREATE TABLE licensees(name TEXT PRIMARY KEY, codeword_index INTEGER NOT NULL UNIQUE);
CREATE TABLE copies(model TEXT NOT NULL REFERENCES models(name),
  licensee TEXT NOT NULL REFERENCES licensees(name), method TEXT NOT NULL,
  options TEXT NOT NULL, strength REAL NOT NULL, codeword TEXT NOT NULL,
  output TEXT NOT NULL, output_sha256 TEXT NOT NULL, created TEXT NOT NULL,
  PRIMARY KEY(model, licensee, method, options));
INSERT INTO meta VALUES('schema_version', '1');
INSERT INTO meta VALUES('created', '2026-11-02T10:00:00Z');
INSERT INTO models VALUES('cat/cow.off', '1c5a25c3047fc6b1b9a39e8f6f6c7b1ad10e06e9aa0e8f06b3c9a8f1d5b3e2a1', 182966, 2904, 5804);
INSERT INTO licensees VALUES('ann', 0);
INSERT INTO licensees VALUES('ben', 1);
INSERT INTO copies VALUES('cat/cow.off', 'ann', 'cho-mean', '{"bits":"64","ecc":"false"}', 0.02, '0123456789abcdef', 'out/cat/cow.off/ann.off', 'aa00000000000000000000000000000000000000000000000000000000000000', '2026-11-02T10:00:01Z');
INSERT INTO copies VALUES('cat/cow.off', 'ben', 'cho-mean', '{"bits":"64","ecc":"false"}', 0.02, 'fedcba9876543210', 'out/cat/cow.off/ben.off', 'bb00000000000000000000000000000000000000000000000000000000000000', '2026-11-02T10:00:02Z');
