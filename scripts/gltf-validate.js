// SPDX-License-Identifier: GPL-3.0-or-later
// The Khronos glTF validator on one file (external buffers and images read
// beside it): prints {"errors", "warnings", "messages"} and exits 1 when
// it reports an error. data/fetch.sh fetches the validator.
//   node scripts/gltf-validate.js FILE [VALIDATOR_DIR]
const fs = require('fs');
const path = require('path');
const file = process.argv[2];
const dir = process.argv[3] || path.join(__dirname, '..', 'data', 'cache', 'tools', 'gltf-validator');
const validator = require(path.resolve(dir));
const external = (uri) =>
  new Promise((ok, no) => {
    try {
      ok(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri)))));
    } catch (e) {
      no(e);
    }
  });
validator
  .validateBytes(new Uint8Array(fs.readFileSync(file)), { uri: file, externalResourceFunction: external })
  .then(
    (r) => {
      const messages = r.issues.messages.filter((m) => m.severity === 0).slice(0, 5);
      console.log(JSON.stringify({
        errors: r.issues.numErrors,
        warnings: r.issues.numWarnings,
        messages: messages.map((m) => m.code + ' ' + (m.pointer || '') + ' ' + m.message),
      }));
      process.exit(r.issues.numErrors > 0 ? 1 : 0);
    },
    (e) => {
      console.log(JSON.stringify({ failed: String(e) }));
      process.exit(2);
    });
