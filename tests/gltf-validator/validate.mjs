// Validates glTF files with the Khronos glTF-Validator and prints one JSON report per line:
// {"file", "errors", "warnings", "infos", "messages": [{code, severity, pointer, message}]}.
// Usage: node validate.mjs FILE...   (exit status 0 when every file was read, errors or not;
// the Rust tests decide what counts).
import { readFile } from "node:fs/promises";
import validator from "gltf-validator";

const severities = ["error", "warning", "info", "hint"];

for (const file of process.argv.slice(2)) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: file,
    maxIssues: 50,
    // Every resource of ours is inside the file (GLB BIN chunk or a data URI).
    externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}`)),
  });
  const issues = report.issues;
  console.log(JSON.stringify({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.map((m) => ({
      code: m.code,
      severity: severities[m.severity] ?? String(m.severity),
      pointer: m.pointer,
      message: m.message,
    })),
  }));
}
