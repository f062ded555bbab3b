//! Reading the SVG figures the `gearbox` binary writes: their texts and their polylines.

/// The text of every `<text>` element, trimmed.
pub fn texts(doc: &roxmltree::Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

/// Every `<polyline>`: whether it is dashed (a `stroke-dasharray`), and its vertices.
pub fn polylines(doc: &roxmltree::Document) -> Vec<(bool, Vec<(f64, f64)>)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .map(|n| {
            let pts = n
                .attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (n.attribute("stroke-dasharray").is_some(), pts)
        })
        .collect()
}
