//! Where a drawn figure put its parts, in pixels, and the checks a program can
//! make of it: every title inside the image and within its panel, every legend
//! inside its plot and over no plotted point.

/// A rectangle of pixels, `x0..x1` × `y0..y1` (y down).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Rect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl Rect {
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Rect { x0, y0, x1, y1 }
    }

    /// A drawing area's pixel range.
    pub fn of((x, y): (std::ops::Range<i32>, std::ops::Range<i32>)) -> Self {
        Rect::new(x.start, y.start, x.end, y.end)
    }

    pub fn contains(&self, (x, y): (i32, i32)) -> bool {
        self.x0 <= x && x < self.x1 && self.y0 <= y && y < self.y1
    }

    pub fn within(&self, outer: &Rect) -> bool {
        outer.x0 <= self.x0 && self.x1 <= outer.x1 && outer.y0 <= self.y0 && self.y1 <= outer.y1
    }

    pub fn overlaps(&self, other: &Rect) -> bool {
        self.x0 < other.x1 && other.x0 < self.x1 && self.y0 < other.y1 && other.y0 < self.y1
    }

    /// Grown by `d` pixels on every side.
    pub fn grown(&self, d: i32) -> Rect {
        Rect::new(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)
    }

    /// Every fourth pixel of the rectangle, edges included: a filled shape's
    /// points for the legend's check.
    pub fn filled(&self) -> Vec<(i32, i32)> {
        let (xa, xb) = (self.x0.min(self.x1), self.x0.max(self.x1));
        let (ya, yb) = (self.y0.min(self.y1), self.y0.max(self.y1));
        let mut v = Vec::new();
        for x in (xa..=xb).step_by(4).chain([xb]) {
            for y in (ya..=yb).step_by(4).chain([yb]) {
                v.push((x, y));
            }
        }
        v
    }
}

/// One panel: its area, its title, its plotting area, its legend, and the
/// pixels its data cover.
#[derive(Clone, Debug, Default)]
pub struct PanelLayout {
    pub area: Rect,
    pub title: Rect,
    pub plot: Rect,
    pub legend: Option<Rect>,
    pub points: Vec<(i32, i32)>,
}

/// A whole figure.
#[derive(Clone, Debug, Default)]
pub struct Layout {
    pub size: (u32, u32),
    pub title: Option<Rect>,
    /// The colour bar, when the figure has one.
    pub scale: Option<PanelLayout>,
    pub panels: Vec<PanelLayout>,
}

impl Layout {
    /// What is wrong with the layout, each in a line; empty when nothing is.
    pub fn problems(&self) -> Vec<String> {
        let image = Rect::new(0, 0, self.size.0 as i32, self.size.1 as i32);
        let mut out = Vec::new();
        if let Some(t) = self.title
            && !t.within(&image)
        {
            out.push(format!(
                "the figure's title {t:?} leaves the image {image:?}"
            ));
        }
        for (i, p) in self.panels.iter().enumerate() {
            if !p.title.within(&p.area) {
                out.push(format!(
                    "panel {i}: its title {:?} leaves its area {:?}",
                    p.title, p.area
                ));
            }
            if let Some(t) = self.title
                && t.overlaps(&p.title)
            {
                out.push(format!("panel {i}: its title runs into the figure's"));
            }
            if let Some(l) = p.legend {
                if !l.within(&p.plot) {
                    out.push(format!(
                        "panel {i}: its legend {l:?} leaves its plot {:?}",
                        p.plot
                    ));
                }
                let covered = p.points.iter().filter(|&&q| l.contains(q)).count();
                if covered > 0 {
                    out.push(format!(
                        "panel {i}: its legend {l:?} covers {covered} plotted pixels"
                    ));
                }
            }
        }
        out
    }
}

/// The pixels along a polyline, about two apart: a legend between two distant
/// points would still cover the line that joins them.
pub fn trace(pixels: &[(i32, i32)]) -> Vec<(i32, i32)> {
    let mut out = Vec::with_capacity(pixels.len());
    for w in pixels.windows(2) {
        let (a, b) = (w[0], w[1]);
        let steps = ((b.0 - a.0).abs().max((b.1 - a.1).abs()) / 2).max(1);
        for s in 0..steps {
            let f = s as f64 / steps as f64;
            out.push((
                a.0 + ((b.0 - a.0) as f64 * f).round() as i32,
                a.1 + ((b.1 - a.1) as f64 * f).round() as i32,
            ));
        }
    }
    out.extend(pixels.last());
    out
}

/// Room kept between a legend and the data, and between it and the plot's edge.
const CLEARANCE: i32 = 4;
const INSET: i32 = 6;

/// The first of the plot's corners and sides (the top ones first) where a
/// legend of `size` covers none of `points`, with a few pixels to spare.
pub fn free_spot(plot: &Rect, (w, h): (i32, i32), points: &[(i32, i32)]) -> Option<Rect> {
    let xs = [
        plot.x1 - INSET - w,
        plot.x0 + INSET,
        (plot.x0 + plot.x1 - w) / 2,
    ];
    let ys = [
        plot.y0 + INSET,
        plot.y1 - INSET - h,
        (plot.y0 + plot.y1 - h) / 2,
    ];
    ys.iter()
        .flat_map(|&y| xs.iter().map(move |&x| Rect::new(x, y, x + w, y + h)))
        .filter(|r| r.within(plot))
        .find(|r| {
            let near = r.grown(CLEARANCE);
            !points.iter().any(|&p| near.contains(p))
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_legend_goes_where_no_point_is() {
        let plot = Rect::new(0, 0, 400, 300);
        // A line along the top: the legend goes to a lower corner.
        let line = trace(&[(0, 10), (399, 10)]);
        let spot = free_spot(&plot, (100, 50), &line).unwrap();
        assert!(spot.y0 > 20, "{spot:?}");
        // Points everywhere: no room.
        let all: Vec<_> = Rect::new(0, 0, 399, 299).filled();
        assert_eq!(free_spot(&plot, (100, 50), &all), None);
    }

    #[test]
    fn the_checks_see_a_covered_point_and_a_clipped_title() {
        let panel = PanelLayout {
            area: Rect::new(0, 0, 100, 100),
            title: Rect::new(-5, 0, 50, 10),
            plot: Rect::new(10, 20, 90, 90),
            legend: Some(Rect::new(20, 30, 40, 40)),
            points: vec![(25, 35)],
        };
        let layout = Layout {
            size: (100, 100),
            panels: vec![panel],
            ..Layout::default()
        };
        let p = layout.problems();
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(p[0].contains("title") && p[1].contains("covers 1"), "{p:?}");
    }
}
