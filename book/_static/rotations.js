// Mark the proof tables that rotations.proofs.report() prints (columns id, statement, method,
// verdict), and their id, statement and verdict cells, for the column widths of rotations.css.
document.addEventListener("DOMContentLoaded", () => {
  for (const table of document.querySelectorAll(".bd-content table")) {
    const heads = [...table.querySelectorAll("thead th")].map((th) => th.textContent.trim().toLowerCase());
    const id = heads.includes("id") ? heads.indexOf("id") : heads.indexOf("identity");
    const statement = heads.indexOf("statement");
    const verdict = heads.includes("verdict") ? heads.indexOf("verdict") : heads.indexOf("result");
    if (statement < 0 || verdict < 0) continue;
    table.classList.add("proof-table");
    for (const row of table.rows) {
      row.cells[id]?.classList.add("proof-id");
      row.cells[statement]?.classList.add("proof-statement");
      row.cells[verdict]?.classList.add("proof-verdict");
    }
  }
});
