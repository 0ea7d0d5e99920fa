// Compiles every *.schema.json in a folder with Ajv in strict mode under the draft each
// declares ($schema), and prints one JSON line per file: {"file", "ok", "error"}.
import Ajv2020 from "ajv/dist/2020.js";
import Ajv from "ajv";
import fs from "node:fs";
import path from "node:path";

const folder = process.argv[2];
for (const file of fs.readdirSync(folder).filter((f) => f.endsWith(".schema.json")).sort()) {
  const schema = JSON.parse(fs.readFileSync(path.join(folder, file), "utf8"));
  const draft2020 = schema.$schema === "https://json-schema.org/draft/2020-12/schema";
  const ajv = draft2020 ? new Ajv2020({ strict: true }) : new Ajv({ strict: true });
  let error = null;
  try {
    ajv.compile(schema);
  } catch (e) {
    error = e.message;
  }
  console.log(JSON.stringify({ file, draft: schema.$schema ?? null, ok: error === null, error }));
}
