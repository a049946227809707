//! A domain's picture description: the `[picture]` table of its `domain.toml`, which says how
//! its states and observations are drawn (the text pictures of `render`, the console's heat map
//! and legend). It is data about the domain's own JSON, kept in the domain's folder, so that no
//! host code knows a domain or a field by its name.
//!
//! A state is drawn as a board of cells (a grid field of cell codes, fixed places, areas that
//! items cover, marks at positions) and as lines for its categorical fields; an observation's
//! egocentric view is drawn like the grid. The codes are named once, in `[[picture.codes]]`.
//! Everything here is checked by [`Picture::check`], its messages naming the offending field.
//! This module depends on nothing of the crate.

use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// `[picture]` in `domain.toml`: how this domain's states and observations are drawn. Every
/// part is optional; what it leaves out is not drawn.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Picture {
    /// The state's field holding the board's cells: a list of columns of cell codes,
    /// `grid[x][y]`, each code named in `codes`.
    #[serde(default)]
    pub grid: Option<String>,
    /// The board's width without a `grid`: a number of cells, or the state's field holding it.
    #[serde(default)]
    pub width: Option<Extent>,
    /// The board's height without a `grid`: a number of cells, or the state's field holding it.
    #[serde(default)]
    pub height: Option<Extent>,
    /// Which way y grows on the board as drawn: `down` (row 0 at the top, the default) or `up`
    /// (row 0 at the bottom: north is y + 1).
    #[serde(default)]
    pub y_axis: YAxis,
    /// The observation's field holding the agent's egocentric view: columns of cell codes,
    /// `view[i][j]`, i from left to right, j from the farthest row to the agent's own, the
    /// agent at the bottom centre looking up.
    #[serde(default)]
    pub view: Option<String>,
    /// What the belief's picture locates, by its name (a code's or a mark's): each cell shows
    /// how much of the belief's weight puts it there.
    #[serde(default)]
    pub belief: Option<String>,
    /// A short text printed beside the board's last row (a legend, a reminder).
    #[serde(default)]
    pub note: Option<String>,
    /// The unit step `[dx, dy]` of each direction number a mark's `facing` field holds (0, 1,
    /// ...): the mark is drawn as an arrow that way.
    #[serde(default)]
    #[schema(value_type = Vec<Vec<i64>>)]
    pub directions: Vec<[i64; 2]>,
    /// The cell codes of the grid, the view, the places and coded categories.
    #[serde(default)]
    pub codes: Vec<Code>,
    /// Fixed cells whose content the state holds (or that always hold one code).
    #[serde(default)]
    pub places: Vec<Place>,
    /// Lists of items in the state, each covering cells.
    #[serde(default)]
    pub areas: Vec<Area>,
    /// Things at one position each, drawn over the board in this order (the last on top).
    #[serde(default)]
    pub marks: Vec<Mark>,
    /// Categorical fields, drawn as lines below the board.
    #[serde(default)]
    pub categories: Vec<Category>,
}

/// A board's extent: a number of cells, or the state's field holding it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(untagged)]
pub enum Extent {
    Cells(u64),
    Field(String),
}

/// Which way y grows on a board as drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum YAxis {
    /// Row 0 at the top.
    #[default]
    Down,
    /// Row 0 at the bottom.
    Up,
}

/// `[[picture.codes]]`: what a cell code means and how it looks.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Code {
    /// The number in the state's JSON (`false` and `true` read as 0 and 1).
    pub code: u64,
    /// Its name, in legends and lines ("wall", "goal").
    pub name: String,
    /// Its character in text pictures.
    #[schema(value_type = String)]
    pub char: char,
    /// Its colour in the console, `#rgb` or `#rrggbb` (none: a colour of the console's).
    #[serde(default)]
    pub colour: Option<String>,
}

/// `[[picture.places]]`: fixed cells, each holding a code.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Place {
    /// The cells, `[[x, y], ...]`.
    #[schema(value_type = Vec<Vec<i64>>)]
    pub at: Vec<[i64; 2]>,
    /// The state's field holding their contents: a list, one code per cell, in `at`'s order.
    #[serde(default)]
    pub field: Option<String>,
    /// Or the one code they always hold.
    #[serde(default)]
    pub code: Option<u64>,
}

/// `[[picture.areas]]`: a list of items in the state, each covering cells.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// What the items are, in legends ("furniture").
    pub name: String,
    /// The state's field holding the list.
    pub field: String,
    /// The item's field listing its cells, `[[x, y], ...]`.
    pub cells: String,
    /// The item's field naming it (a string): its cells are drawn by the name's first letter,
    /// upper case, and the console names them so.
    #[serde(default)]
    pub label: Option<String>,
    /// Or the character every item is drawn with.
    #[serde(default)]
    #[schema(value_type = Option<String>)]
    pub char: Option<char>,
    /// The items' colour in the console.
    #[serde(default)]
    pub colour: Option<String>,
}

/// `[[picture.marks]]`: a thing at one position of the board.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Mark {
    /// Its name, in legends and for `belief` ("agent", "apple").
    pub name: String,
    /// The state's field holding its cell as `[x, y]` (null: not on the board).
    #[serde(default)]
    pub field: Option<String>,
    /// Or the state's field holding its x ...
    #[serde(default)]
    pub x: Option<String>,
    /// ... and the one holding its y (none: the board's row 0).
    #[serde(default)]
    pub y: Option<String>,
    /// Its character in text pictures.
    #[schema(value_type = String)]
    pub char: char,
    /// The state's field holding the direction it faces, a number indexing `directions`: it is
    /// drawn as an arrow, and the observation's `view` is seen from it.
    #[serde(default)]
    pub facing: Option<String>,
    /// Its colour in the console.
    #[serde(default)]
    pub colour: Option<String>,
}

/// `[[picture.categories]]`: a field whose value is one of a few named values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct Category {
    /// The state's field: a number (`false` and `true` read as 0 and 1), or null for none.
    pub field: String,
    /// What it tells of ("tiger"): the line reads "tiger: left", the belief "P(tiger left)".
    pub what: String,
    /// The name of each value 0, 1, ...; without them the value is a code named in `codes`
    /// (and the belief shows the most likely state's).
    #[serde(default)]
    pub names: Vec<String>,
    /// With `here` and `elsewhere`: the values drawn side by side as places, e.g.
    /// `[ left door: TIGER ]  [ right door: treasure ]` for slot `door`.
    #[serde(default)]
    pub slot: Option<String>,
    /// What the place of the state's value shows.
    #[serde(default)]
    pub here: Option<String>,
    /// What the other places show.
    #[serde(default)]
    pub elsewhere: Option<String>,
}

/// The most codes, places, areas, marks or categories one picture may list.
const MAX_ENTRIES: usize = 256;
/// The most cells one place may list, and the largest board drawn.
pub const MAX_CELLS: u64 = 1024;
/// The longest name, field name or note.
const MAX_TEXT: usize = 200;

fn text(name: &str, value: &str) -> Result<(), String> {
    if value.is_empty() || value.chars().count() > MAX_TEXT {
        return Err(format!("`{name}` must be 1 to {MAX_TEXT} characters"));
    }
    if value.chars().any(char::is_control) {
        return Err(format!("`{name}` must not hold control characters"));
    }
    Ok(())
}

fn glyph(name: &str, c: char) -> Result<(), String> {
    if c.is_control() {
        return Err(format!("`{name}` must be a printable character, not {c:?}"));
    }
    Ok(())
}

/// Whether `colour` is `#rgb` or `#rrggbb`.
fn colour(name: &str, colour: &Option<String>) -> Result<(), String> {
    let Some(c) = colour else { return Ok(()) };
    let hex = c.strip_prefix('#').unwrap_or("");
    if !(hex.len() == 3 || hex.len() == 6) || !hex.chars().all(|h| h.is_ascii_hexdigit()) {
        return Err(format!(
            "`{name}` must be a colour as `#rgb` or `#rrggbb`, not `{c}`"
        ));
    }
    Ok(())
}

fn bounded<T>(name: &str, list: &[T]) -> Result<(), String> {
    if list.len() > MAX_ENTRIES {
        return Err(format!("`{name}` may list at most {MAX_ENTRIES} entries"));
    }
    Ok(())
}

impl Picture {
    /// The code entry of `code`.
    pub fn code(&self, code: u64) -> Option<&Code> {
        self.codes.iter().find(|c| c.code == code)
    }

    /// Whether the picture draws a board (a grid, places, areas or marks).
    pub fn has_board(&self) -> bool {
        self.grid.is_some()
            || !self.places.is_empty()
            || !self.areas.is_empty()
            || !self.marks.is_empty()
    }

    /// Checks the description against the rules every domain's follows; the message names the
    /// offending field (`picture.codes[2].colour`).
    pub fn check(&self) -> Result<(), String> {
        self.check_fields()?;
        self.check_lists()?;
        self.check_places()?;
        self.check_areas()?;
        self.check_marks()?;
        self.check_categories()?;
        let p = "picture";
        if let Some(belief) = &self.belief {
            let named = self.codes.iter().any(|c| &c.name == belief)
                || self.marks.iter().any(|m| &m.name == belief);
            if !named {
                return Err(format!(
                    "`{p}.belief` must name one of `{p}.codes` or `{p}.marks`, not `{belief}`"
                ));
            }
        }
        if self.view.is_some() && self.codes.is_empty() {
            return Err(format!("`{p}.view` needs `{p}.codes` to draw its cells"));
        }
        Ok(())
    }

    /// The text fields, and the board's extent: the grid's own, else given.
    fn check_fields(&self) -> Result<(), String> {
        let p = "picture";
        for (name, value) in [
            ("grid", &self.grid),
            ("view", &self.view),
            ("belief", &self.belief),
            ("note", &self.note),
        ] {
            if let Some(value) = value {
                text(&format!("{p}.{name}"), value)?;
            }
        }
        for (name, extent) in [("width", &self.width), ("height", &self.height)] {
            match extent {
                Some(_) if self.grid.is_some() => {
                    return Err(format!(
                        "`{p}.{name}` is the grid's own: leave it out when `{p}.grid` is set"
                    ))
                }
                None if self.has_board() && self.grid.is_none() => {
                    return Err(format!(
                    "`{p}.{name}` is needed (a number or a field) when the board has no `{p}.grid`"
                ))
                }
                Some(Extent::Cells(n)) if !(1..=MAX_CELLS).contains(n) => {
                    return Err(format!("`{p}.{name}` must be 1 to {MAX_CELLS}, not {n}"))
                }
                Some(Extent::Field(f)) => text(&format!("{p}.{name}"), f)?,
                _ => {}
            }
        }
        Ok(())
    }

    /// The lists' lengths, the directions (unit steps) and the codes (each named, drawn and
    /// listed once).
    fn check_lists(&self) -> Result<(), String> {
        let p = "picture";
        bounded(&format!("{p}.directions"), &self.directions)?;
        bounded(&format!("{p}.codes"), &self.codes)?;
        bounded(&format!("{p}.places"), &self.places)?;
        bounded(&format!("{p}.areas"), &self.areas)?;
        bounded(&format!("{p}.marks"), &self.marks)?;
        bounded(&format!("{p}.categories"), &self.categories)?;
        for (i, step) in self.directions.iter().enumerate() {
            if step.iter().any(|d| d.abs() > 1) || *step == [0, 0] {
                return Err(format!(
                    "`{p}.directions[{i}]` must be a unit step such as [1, 0] or [0, -1], not {step:?}"
                ));
            }
        }
        for (i, c) in self.codes.iter().enumerate() {
            let at = format!("{p}.codes[{i}]");
            text(&format!("{at}.name"), &c.name)?;
            glyph(&format!("{at}.char"), c.char)?;
            colour(&format!("{at}.colour"), &c.colour)?;
            if self.codes[..i].iter().any(|o| o.code == c.code) {
                return Err(format!("`{at}.code`: code {} is listed twice", c.code));
            }
        }
        Ok(())
    }

    /// Each place: its cells, and either the state's field of contents or a listed code.
    fn check_places(&self) -> Result<(), String> {
        let p = "picture";
        let known = |at: &str, code: u64| match self.code(code) {
            Some(_) => Ok(()),
            None => Err(format!("`{at}`: code {code} is not listed in `{p}.codes`")),
        };
        for (i, place) in self.places.iter().enumerate() {
            let at = format!("{p}.places[{i}]");
            if place.at.is_empty() || place.at.len() as u64 > MAX_CELLS {
                return Err(format!("`{at}.at` must list 1 to {MAX_CELLS} cells"));
            }
            if place
                .at
                .iter()
                .flatten()
                .any(|&v| v < 0 || v as u64 >= MAX_CELLS)
            {
                return Err(format!(
                    "`{at}.at`: every coordinate must be 0 to {}",
                    MAX_CELLS - 1
                ));
            }
            match (&place.field, place.code) {
                (Some(field), None) => text(&format!("{at}.field"), field)?,
                (None, Some(code)) => known(&format!("{at}.code"), code)?,
                _ => {
                    return Err(format!(
                    "`{at}` needs exactly one of `field` (the state's list of contents) and `code`"
                ))
                }
            }
        }
        Ok(())
    }

    /// Each area: its names and colour, and either a label field or a glyph.
    fn check_areas(&self) -> Result<(), String> {
        let p = "picture";
        for (i, area) in self.areas.iter().enumerate() {
            let at = format!("{p}.areas[{i}]");
            text(&format!("{at}.name"), &area.name)?;
            text(&format!("{at}.field"), &area.field)?;
            text(&format!("{at}.cells"), &area.cells)?;
            colour(&format!("{at}.colour"), &area.colour)?;
            match (&area.label, area.char) {
                (Some(label), None) => text(&format!("{at}.label"), label)?,
                (None, Some(c)) => glyph(&format!("{at}.char"), c)?,
                _ => {
                    return Err(format!(
                    "`{at}` needs exactly one of `label` (the item's field naming it) and `char`"
                ))
                }
            }
        }
        Ok(())
    }

    /// Each mark: its name (listed once), glyph and colour, where it is (a pair field, or x
    /// and y fields) and which way it faces.
    fn check_marks(&self) -> Result<(), String> {
        let p = "picture";
        for (i, mark) in self.marks.iter().enumerate() {
            let at = format!("{p}.marks[{i}]");
            text(&format!("{at}.name"), &mark.name)?;
            glyph(&format!("{at}.char"), mark.char)?;
            colour(&format!("{at}.colour"), &mark.colour)?;
            if self.marks[..i].iter().any(|o| o.name == mark.name) {
                return Err(format!("`{at}.name`: `{}` is listed twice", mark.name));
            }
            match (&mark.field, &mark.x, &mark.y) {
                (Some(field), None, None) => text(&format!("{at}.field"), field)?,
                (None, Some(x), y) => {
                    text(&format!("{at}.x"), x)?;
                    if let Some(y) = y {
                        text(&format!("{at}.y"), y)?;
                    }
                }
                _ => {
                    return Err(format!(
                        "`{at}` needs either `field` (an [x, y] pair) or `x` (and optionally `y`), not both"
                    ))
                }
            }
            if let Some(facing) = &mark.facing {
                text(&format!("{at}.facing"), facing)?;
                if self.directions.is_empty() {
                    return Err(format!(
                        "`{at}.facing` needs `{p}.directions`, the unit step of each direction number"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Each category: its fields and names, and its slot, here and elsewhere together.
    fn check_categories(&self) -> Result<(), String> {
        let p = "picture";
        for (i, category) in self.categories.iter().enumerate() {
            let at = format!("{p}.categories[{i}]");
            text(&format!("{at}.field"), &category.field)?;
            text(&format!("{at}.what"), &category.what)?;
            bounded(&format!("{at}.names"), &category.names)?;
            for (j, name) in category.names.iter().enumerate() {
                text(&format!("{at}.names[{j}]"), name)?;
            }
            let sides = [&category.slot, &category.here, &category.elsewhere];
            if sides.iter().any(|s| s.is_some()) {
                if sides.iter().any(|s| s.is_none()) || category.names.is_empty() {
                    return Err(format!(
                        "`{at}`: `slot`, `here` and `elsewhere` go together, with `names`"
                    ));
                }
                for (name, value) in [
                    ("slot", sides[0]),
                    ("here", sides[1]),
                    ("elsewhere", sides[2]),
                ] {
                    text(
                        &format!("{at}.{name}"),
                        value.as_deref().unwrap_or_default(),
                    )?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Picture, String> {
        let picture: Picture = toml::from_str(text).map_err(|e| e.to_string())?;
        picture.check()?;
        Ok(picture)
    }

    #[test]
    fn a_picture_is_checked_and_each_message_names_its_field() {
        let good = r##"
grid = "grid"
belief = "goal"
directions = [[1, 0], [0, 1], [-1, 0], [0, -1]]
codes = [{ code = 2, name = "wall", char = "#", colour = "#4a505a" },
         { code = 10, name = "goal", char = "G" }]
marks = [{ name = "agent", field = "agent_pos", char = "A", facing = "agent_dir" }]
"##;
        let picture = parse(good).expect("a good picture");
        assert_eq!(picture.code(10).unwrap().name, "goal");
        for (text, field) in [
            ("grid = \"g\"\nwidth = 3\n", "`picture.width`"),
            ("marks = [{ name = \"a\", x = \"x\", char = \"A\" }]\n", "`picture.width`"),
            ("codes = [{ code = 1, name = \"a\", char = \"a\", colour = \"red; x\" }]\n", "`picture.codes[0].colour`"),
            ("codes = [{ code = 1, name = \"a\", char = \"a\" }, { code = 1, name = \"b\", char = \"b\" }]\n", "`picture.codes[1].code`"),
            ("width = 2\nheight = 1\nplaces = [{ at = [[0, 0]], code = 4 }]\n", "`picture.places[0].code`"),
            ("belief = \"nothing\"\n", "`picture.belief`"),
            ("width = 2\nheight = 1\nmarks = [{ name = \"a\", x = \"x\", char = \"A\", facing = \"d\" }]\n", "`picture.marks[0].facing`"),
            ("categories = [{ field = \"f\", what = \"w\", slot = \"door\" }]\n", "`picture.categories[0]`"),
        ] {
            let message = parse(text).unwrap_err();
            assert!(message.contains(field), "{text}: {message}");
        }
        let unknown = parse("grid = \"grid\"\ncolours = []\n").unwrap_err();
        assert!(unknown.contains("unknown field `colours`"), "{unknown}");
    }
}
