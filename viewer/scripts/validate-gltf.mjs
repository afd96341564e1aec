// Validate .glb/.gltf files with the Khronos glTF-Validator; print one JSON line per file:
// {"file", "errors", "warnings", "infos", "hints", "messages": [first few]}. Exit 1 on errors.
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";

let failed = false;
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(data, { maxIssues: 100 });
  const issues = report.issues;
  const line = {
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    messages: issues.messages.slice(0, 10).map((m) => `${m.code} ${m.pointer ?? ""}: ${m.message}`),
  };
  if (issues.numErrors > 0) failed = true;
  console.log(JSON.stringify(line));
}
process.exit(failed ? 1 : 0);
