// Mark the proof tables that rotations.proofs.report() prints (columns id, statement, method,
// verdict), and the cells of each column, for the column widths of rotations.css.
document.addEventListener("DOMContentLoaded", () => {
  const names = { id: "id", identity: "id", statement: "statement", method: "method",
                  verdict: "verdict", result: "verdict" };
  for (const table of document.querySelectorAll(".bd-content table")) {
    const heads = [...table.querySelectorAll("thead th")].map((th) => th.textContent.trim().toLowerCase());
    if (!heads.includes("statement") || !(heads.includes("verdict") || heads.includes("result"))) continue;
    table.classList.add("proof-table");
    for (const row of table.rows) {
      [...row.cells].forEach((cell, k) => cell.classList.add(`proof-${names[heads[k]] || "other"}`));
    }
  }
});
