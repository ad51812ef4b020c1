//! The README's results section, made from `REPORT.md` and spliced between the README's markers
//! (`synergrasp reproduce --update-readme`).
use std::path::Path;

/// First line of the README's generated results section.
pub const README_BEGIN: &str = "<!-- results: written by `synergrasp reproduce --update-readme README.md` from results/REPORT.md; edits here are overwritten -->";
/// Last line of the README's generated results section.
pub const README_END: &str = "<!-- end of results -->";

/// The README's results section made from a report: every table and paragraph of it, its
/// headings one level down, without the figures (PNG files that stay next to the report).
pub fn readme_section(report: &str) -> String {
    let mut out = String::new();
    let mut after_figure = false;
    for line in report.lines() {
        if line.starts_with("# ") {
            continue; // the report's title; the README's section has its own
        }
        if line.starts_with("![") {
            after_figure = true;
            continue;
        }
        // a figure's caption: the italic line after it
        if after_figure && (line.is_empty() || (line.starts_with('*') && line.ends_with('*'))) {
            after_figure = !line.starts_with('*');
            continue;
        }
        after_figure = false;
        if line.starts_with("## ") || line.starts_with("### ") {
            out.push('#');
        }
        out.push_str(line);
        out.push('\n');
    }
    // no run of blank lines where figures were
    while out.contains("\n\n\n") {
        out = out.replace("\n\n\n", "\n\n");
    }
    out.trim().to_string()
}

/// `readme` with the text between [`README_BEGIN`] and [`README_END`] replaced by `section`.
pub fn splice_readme(readme: &str, section: &str) -> Result<String, String> {
    let missing = |m: &str| format!("the README has no line `{m}`: add the two marker lines where the results go");
    let begin = readme.find(README_BEGIN).ok_or_else(|| missing(README_BEGIN))?;
    let end = readme[begin..].find(README_END).map(|i| begin + i).ok_or_else(|| missing(README_END))?;
    Ok(format!("{}{README_BEGIN}\n\n{section}\n\n{}", &readme[..begin], &readme[end..]))
}

/// Replaces the results section of the README `readme` with the tables of the report `report`
/// ([`readme_section`], [`splice_readme`]); the rest of the file is kept.
pub fn update_readme(readme: &Path, report: &Path) -> Result<(), String> {
    let text = std::fs::read_to_string(readme).map_err(|e| format!("cannot read {}: {e}", readme.display()))?;
    let section = readme_section(&std::fs::read_to_string(report).map_err(|e| format!("cannot read {}: {e}", report.display()))?);
    let spliced = splice_readme(&text, &section).map_err(|e| format!("{}: {e}", readme.display()))?;
    std::fs::write(readme, spliced).map_err(|e| format!("cannot write {}: {e}", readme.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readme_section_keeps_the_tables_and_drops_the_figures() {
        let report = "# synergrasp: reproduction report\n\nWritten by x.\n\n## 2. Reproduction\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n![Fig. 2: x](plots/f.png)\n\n*Fig. 2: x.*\n\n### Fig. 11\n\ntext *with* stars\n";
        let s = readme_section(report);
        assert_eq!(s, "Written by x.\n\n### 2. Reproduction\n\n| a | b |\n|---|---|\n| 1 | 2 |\n\n#### Fig. 11\n\ntext *with* stars");
    }

    #[test]
    fn splicing_replaces_only_the_results_section() {
        let readme = format!("intro\n{README_BEGIN}\nold\n{README_END}\nrest\n");
        let new = splice_readme(&readme, "new table").unwrap();
        assert_eq!(new, format!("intro\n{README_BEGIN}\n\nnew table\n\n{README_END}\nrest\n"));
        assert_eq!(splice_readme(&new, "new table").unwrap(), new, "splicing is idempotent");
        let e = splice_readme("no markers", "x").unwrap_err();
        assert!(e.contains(README_BEGIN), "{e}");
        // the repository's README has its section, written by the command
        let ours = include_str!("../../../README.md");
        let body = &ours[ours.find(README_BEGIN).expect("README.md has the results markers")..];
        assert!(body.contains(README_END) && body.contains("| static reproduction RMSE, k = 8, all grasps |"));
    }
}
