//! A figure as SVG text, from the layout in `figure`: the same rectangles,
//! ticks, legend rows and marker rows as the PNG.

use super::figure::{
    Figure, LABEL_SIZE, PanelLayout, TITLE_LINE_PX, TITLE_SIZE, layout, title_lines,
};
use super::text;

/// Text made safe for XML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn rgb(c: [u8; 3]) -> String {
    format!("rgb({},{},{})", c[0], c[1], c[2])
}

/// One panel's frame, ticks, titles, curves, legend and markers.
fn panel(s: &mut String, p: &super::figure::Panel, l: &PanelLayout) {
    let (x0, y0, x1, y1) = l.rect;
    s.push_str(&format!(
        "<rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#444\"/>\n",
        x1 - x0,
        y1 - y0
    ));
    for (v, label) in &l.x_ticks {
        let (px, _) = l.axis_to_px(*v, l.y_range.0);
        s.push_str(&format!(
            "<line x1=\"{px:.1}\" y1=\"{y1}\" x2=\"{px:.1}\" y2=\"{}\" stroke=\"#444\"/>\n<text x=\"{px:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
            y1 + 5.0,
            y1 + 20.0,
            escape(label)
        ));
    }
    for (v, label) in &l.y_ticks {
        let (_, py) = l.axis_to_px(l.x_range.0, *v);
        s.push_str(&format!(
            "<line x1=\"{}\" y1=\"{py:.1}\" x2=\"{x0}\" y2=\"{py:.1}\" stroke=\"#444\"/>\n<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"end\">{}</text>\n",
            x0 - 5.0,
            x0 - 8.0,
            py + 5.0,
            escape(label)
        ));
    }
    s.push_str(&format!(
        "<text x=\"{x0}\" y=\"{:.1}\">{}</text>\n<text x=\"{:.1}\" y=\"{:.1}\" text-anchor=\"middle\">{}</text>\n",
        y0 - 7.0,
        escape(&p.y_label),
        0.5 * (x0 + x1),
        y1 + 42.0,
        escape(&p.x_label)
    ));
    s.push_str(&format!(
        "<clipPath id=\"c{y0}\"><rect x=\"{x0}\" y=\"{y0}\" width=\"{}\" height=\"{}\"/></clipPath>\n<g clip-path=\"url(#c{y0})\">\n",
        x1 - x0,
        y1 - y0
    ));
    for m in &l.markers {
        s.push_str(&format!(
            "<line x1=\"{:.1}\" y1=\"{y0}\" x2=\"{:.1}\" y2=\"{y1}\" stroke=\"#888\" stroke-dasharray=\"4 3\"/>\n",
            m.x_px, m.x_px
        ));
    }
    for ser in &p.series {
        series(s, ser, l);
    }
    s.push_str("</g>\n");
    for m in l.markers.iter().filter(|m| !m.label.is_empty()) {
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"#333\">{}</text>\n",
            m.label_x_px,
            l.marker_row_top(m.row) + 15.0,
            escape(&m.label)
        ));
    }
    legend(s, p, x1, l);
}

/// One curve: dots, or a line broken where the axis cannot show a point.
fn series(s: &mut String, ser: &super::figure::Series, l: &PanelLayout) {
    let col = rgb(ser.color);
    let mapped: Vec<Option<(f64, f64)>> = ser.points.iter().map(|&(x, y)| l.to_px(x, y)).collect();
    let pts: Vec<(f64, f64)> = mapped.iter().flatten().copied().collect();
    if ser.dots {
        let r = if pts.len() > 200 { 1.2 } else { 2.5 };
        for (px, py) in pts {
            s.push_str(&format!(
                "<circle cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"{r}\" fill=\"{col}\"/>\n"
            ));
        }
    } else {
        // a point the axis cannot show breaks the line
        for run in mapped.split(|p| p.is_none()).filter(|r| r.len() > 1) {
            let list: Vec<String> = run
                .iter()
                .flatten()
                .map(|(a, b)| format!("{a:.1},{b:.1}"))
                .collect();
            s.push_str(&format!(
                "<polyline fill=\"none\" stroke=\"{col}\" stroke-width=\"1.4\" points=\"{}\"/>\n",
                list.join(" ")
            ));
        }
    }
}

/// The legend: a row per named curve (a panel's only, unnamed one takes
/// none), right-aligned inside the frame whose right edge is `x1`.
fn legend(s: &mut String, p: &super::figure::Panel, x1: f64, l: &PanelLayout) {
    let names = p.series.iter().map(|s| text::width_px(&s.name, LABEL_SIZE));
    let legend_w = names.fold(0.0, f64::max);
    // unnamed curves (a panel's only one) take no legend row
    for (i, ser) in p.series.iter().filter(|s| !s.name.is_empty()).enumerate() {
        let y = l.legend_row_top(i) + 10.0;
        let x = x1 - 12.0 - legend_w - 28.0;
        if ser.dots {
            s.push_str(&format!(
                "<circle cx=\"{:.1}\" cy=\"{y:.1}\" r=\"2.5\" fill=\"{}\"/>\n",
                x + 10.0,
                rgb(ser.color)
            ));
        } else {
            s.push_str(&format!(
                "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"{}\" stroke-width=\"2\"/>\n",
                x + 20.0,
                rgb(ser.color)
            ));
        }
        s.push_str(&format!(
            "<text x=\"{:.1}\" y=\"{:.1}\" fill=\"{}\">{}</text>\n",
            x + 28.0,
            y + 5.0,
            rgb(ser.color),
            escape(&ser.name)
        ));
    }
}

/// The figure as SVG.
pub(super) fn render(f: &Figure) -> String {
    let ((w, h), panels) = layout(f);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" font-family=\"{}\" font-size=\"{LABEL_SIZE}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        text::FAMILY,
    );
    for (i, line) in title_lines(&f.title).iter().enumerate() {
        s.push_str(&format!(
            "<text x=\"12\" y=\"{:.1}\" font-size=\"{TITLE_SIZE}\">{}</text>\n",
            24.0 + TITLE_LINE_PX * i as f64,
            escape(line)
        ));
    }
    for (p, l) in f.panels.iter().zip(&panels) {
        panel(&mut s, p, l);
    }
    s + "</svg>\n"
}
