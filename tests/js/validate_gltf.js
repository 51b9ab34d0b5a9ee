// Validates a .glb or .gltf with the Khronos glTF validator; prints the report's counts and
// first messages as JSON. Exit 0 without errors, 1 with errors, 2 when it cannot run.
// Usage: node tests/js/validate_gltf.js FILE
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed: run (cd tests/js && npm ci) or scripts/setup.sh test');
  process.exit(2);
}
const file = process.argv[2];
if (!file) {
  console.error('usage: node validate_gltf.js FILE');
  process.exit(2);
}
const bytes = new Uint8Array(fs.readFileSync(file));
const externalResourceFunction = (uri) => Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri)))));
validator.validateBytes(bytes, {uri: path.basename(file), maxIssues: 100, externalResourceFunction}).then((report) => {
  const issues = report.issues;
  console.log(JSON.stringify({errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos,
                              messages: issues.messages.slice(0, 10)}));
  process.exit(issues.numErrors === 0 ? 0 : 1);
}).catch((e) => {
  console.error(String(e));
  process.exit(2);
});
