//! Characters the grammar must not meet unannounced: control characters, bidirectional-text
//! controls, and look-alikes of the characters the language uses (an Ohm sign for the Omega
//! of `kΩ`, a no-break space, smart quotes, dashes, full-width forms). Each is named by its
//! code point and, where the fix is clear, by what to write instead.

/// What the parser is given in place of a reported character.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Parse {
    /// Spaces of the same byte length: the character meant nothing, or a space.
    Blank,
    /// This text, padded with spaces to the character's byte length.
    As(&'static str),
    /// The character itself: the grammar accepts it where it is meant (`×` as `*`), or the
    /// parser's own error at it is a repeat of ours.
    Keep,
}

/// How the pre-scan treats one character outside comments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Class {
    /// Part of the language (`µ`, `Ω`, `°`, a byte order mark).
    Fine,
    /// A control character, or a bidirectional-text control (reported in comments too).
    Control {
        bidi: bool,
    },
    LookAlike(&'static LookAlike),
    /// A full-width form of this ASCII character.
    FullWidth(char),
    /// A superscript digit or minus, as in `m²`: an exponent.
    Superscript(char),
    /// A character of no use outside comments (`β`, `→`).
    Foreign,
}

#[derive(Debug, PartialEq, Eq)]
pub(super) struct LookAlike {
    pub c: char,
    pub name: &'static str,
    /// What it is taken for, in a message: "`Ω` (U+03A9), the Omega of units".
    pub looks_like: &'static str,
    pub help: &'static str,
    pub parse: Parse,
}

impl LookAlike {
    /// A space or an invisible character: shown by its code point only.
    pub fn is_invisible(&self) -> bool {
        self.looks_like == SPACE || self.looks_like == INVISIBLE
    }
}

const fn la(
    c: char,
    name: &'static str,
    looks_like: &'static str,
    help: &'static str,
    parse: Parse,
) -> LookAlike {
    LookAlike {
        c,
        name,
        looks_like,
        help,
        parse,
    }
}

const SPACE: &str = "a plain space";
const WRITE_SPACE: &str = "replace it with a plain space";
const INVISIBLE: &str = "nothing (it is invisible)";
const REMOVE_INVISIBLE: &str = "delete it: it is invisible, often pasted along with copied text";
const QUOTE: &str = "a quotation mark";
const REMOVE_QUOTE: &str =
    "delete it: .drive files have no quoted text; names and units are written bare";
const DASH: &str = "`-` or `--`";
const WRITE_DASH: &str = "write `--` to connect two nodes (`a -- b`) and `-` to subtract or negate";
const TIMES: &str = "`*`";
const WRITE_TIMES: &str = "write `*`: `N*m`, `2 * x`";
const OVER: &str = "`/`";
const WRITE_OVER: &str = "write `/`: `N*m/rad`, `x / 2`";
const DEGREE: &str = "`°` (U+00B0 DEGREE SIGN)";
const WRITE_DEGREE: &str = "write `deg` or `°` (U+00B0)";

/// Look-alikes with a clear fix, sorted by character for the binary search.
static LOOK_ALIKES: &[LookAlike] = &[
    la('\u{A0}', "NO-BREAK SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la(
        '\u{AB}',
        "LEFT-POINTING DOUBLE ANGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{AD}',
        "SOFT HYPHEN",
        INVISIBLE,
        REMOVE_INVISIBLE,
        Parse::Blank,
    ),
    la('\u{B7}', "MIDDLE DOT", TIMES, WRITE_TIMES, Parse::Keep),
    la(
        '\u{BA}',
        "MASCULINE ORDINAL INDICATOR",
        DEGREE,
        WRITE_DEGREE,
        Parse::As("°"),
    ),
    la(
        '\u{BB}',
        "RIGHT-POINTING DOUBLE ANGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{D7}',
        "MULTIPLICATION SIGN",
        TIMES,
        WRITE_TIMES,
        Parse::Keep,
    ),
    la('\u{F7}', "DIVISION SIGN", OVER, WRITE_OVER, Parse::Keep),
    la(
        '\u{2DA}',
        "RING ABOVE",
        DEGREE,
        WRITE_DEGREE,
        Parse::As("°"),
    ),
    la(
        '\u{3BC}',
        "GREEK SMALL LETTER MU",
        "`µ` (U+00B5 MICRO SIGN), the micro prefix",
        "write `u` or `µ` (U+00B5 MICRO SIGN) for micro: `um`, `µm`",
        Parse::As("µ"),
    ),
    la('\u{2002}', "EN SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la('\u{2003}', "EM SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la(
        '\u{2004}',
        "THREE-PER-EM SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
    la(
        '\u{2005}',
        "FOUR-PER-EM SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
    la(
        '\u{2006}',
        "SIX-PER-EM SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
    la('\u{2007}', "FIGURE SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la(
        '\u{2008}',
        "PUNCTUATION SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
    la('\u{2009}', "THIN SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la('\u{200A}', "HAIR SPACE", SPACE, WRITE_SPACE, Parse::Blank),
    la(
        '\u{200B}',
        "ZERO WIDTH SPACE",
        INVISIBLE,
        REMOVE_INVISIBLE,
        Parse::Blank,
    ),
    la(
        '\u{200C}',
        "ZERO WIDTH NON-JOINER",
        INVISIBLE,
        REMOVE_INVISIBLE,
        Parse::Blank,
    ),
    la(
        '\u{200D}',
        "ZERO WIDTH JOINER",
        INVISIBLE,
        REMOVE_INVISIBLE,
        Parse::Blank,
    ),
    la('\u{2010}', "HYPHEN", DASH, WRITE_DASH, Parse::Keep),
    la(
        '\u{2011}',
        "NON-BREAKING HYPHEN",
        DASH,
        WRITE_DASH,
        Parse::Keep,
    ),
    la('\u{2012}', "FIGURE DASH", DASH, WRITE_DASH, Parse::Keep),
    la('\u{2013}', "EN DASH", DASH, WRITE_DASH, Parse::Keep),
    la('\u{2014}', "EM DASH", DASH, WRITE_DASH, Parse::Keep),
    la('\u{2015}', "HORIZONTAL BAR", DASH, WRITE_DASH, Parse::Keep),
    la(
        '\u{2018}',
        "LEFT SINGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{2019}',
        "RIGHT SINGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{201A}',
        "SINGLE LOW-9 QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{201B}',
        "SINGLE HIGH-REVERSED-9 QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{201C}',
        "LEFT DOUBLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{201D}',
        "RIGHT DOUBLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{201E}',
        "DOUBLE LOW-9 QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la('\u{2032}', "PRIME", QUOTE, REMOVE_QUOTE, Parse::Blank),
    la(
        '\u{2033}',
        "DOUBLE PRIME",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{2039}',
        "SINGLE LEFT-POINTING ANGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la(
        '\u{203A}',
        "SINGLE RIGHT-POINTING ANGLE QUOTATION MARK",
        QUOTE,
        REMOVE_QUOTE,
        Parse::Blank,
    ),
    la('\u{2044}', "FRACTION SLASH", OVER, WRITE_OVER, Parse::Keep),
    la(
        '\u{205F}',
        "MEDIUM MATHEMATICAL SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
    la(
        '\u{2060}',
        "WORD JOINER",
        INVISIBLE,
        REMOVE_INVISIBLE,
        Parse::Blank,
    ),
    la(
        '\u{2126}',
        "OHM SIGN",
        "`Ω` (U+03A9 GREEK CAPITAL LETTER OMEGA), the letter of `kΩ`",
        "write `ohm`, or `Ω` as U+03A9 GREEK CAPITAL LETTER OMEGA: `mohm`, `mΩ`",
        Parse::As("ohm"),
    ),
    la('\u{2212}', "MINUS SIGN", "`-`", "write `-`", Parse::Keep),
    la('\u{2215}', "DIVISION SLASH", OVER, WRITE_OVER, Parse::Keep),
    la(
        '\u{2217}',
        "ASTERISK OPERATOR",
        TIMES,
        WRITE_TIMES,
        Parse::Keep,
    ),
    la(
        '\u{2218}',
        "RING OPERATOR",
        DEGREE,
        WRITE_DEGREE,
        Parse::As("deg"),
    ),
    la(
        '\u{2219}',
        "BULLET OPERATOR",
        TIMES,
        WRITE_TIMES,
        Parse::Keep,
    ),
    la('\u{22C5}', "DOT OPERATOR", TIMES, WRITE_TIMES, Parse::Keep),
    la(
        '\u{3000}',
        "IDEOGRAPHIC SPACE",
        SPACE,
        WRITE_SPACE,
        Parse::Blank,
    ),
];

/// Cyrillic and Greek letters that look like Latin ones, and the Latin letter.
const LATIN_LOOK_ALIKES: &[(char, char)] = &[
    ('\u{391}', 'A'),
    ('\u{392}', 'B'),
    ('\u{395}', 'E'),
    ('\u{396}', 'Z'),
    ('\u{397}', 'H'),
    ('\u{399}', 'I'),
    ('\u{39A}', 'K'),
    ('\u{39C}', 'M'),
    ('\u{39D}', 'N'),
    ('\u{39F}', 'O'),
    ('\u{3A1}', 'P'),
    ('\u{3A4}', 'T'),
    ('\u{3A5}', 'Y'),
    ('\u{3A7}', 'X'),
    ('\u{3BF}', 'o'),
    ('\u{405}', 'S'),
    ('\u{406}', 'I'),
    ('\u{408}', 'J'),
    ('\u{410}', 'A'),
    ('\u{412}', 'B'),
    ('\u{415}', 'E'),
    ('\u{41A}', 'K'),
    ('\u{41C}', 'M'),
    ('\u{41D}', 'H'),
    ('\u{41E}', 'O'),
    ('\u{420}', 'P'),
    ('\u{421}', 'C'),
    ('\u{422}', 'T'),
    ('\u{425}', 'X'),
    ('\u{430}', 'a'),
    ('\u{435}', 'e'),
    ('\u{43E}', 'o'),
    ('\u{440}', 'p'),
    ('\u{441}', 'c'),
    ('\u{443}', 'y'),
    ('\u{445}', 'x'),
    ('\u{455}', 's'),
    ('\u{456}', 'i'),
    ('\u{458}', 'j'),
];

/// The Latin letter a Cyrillic or Greek one looks like.
pub(super) fn latin_look_alike(c: char) -> Option<char> {
    LATIN_LOOK_ALIKES
        .binary_search_by_key(&c, |&(k, _)| k)
        .ok()
        .map(|i| LATIN_LOOK_ALIKES[i].1)
}

pub(super) fn classify(c: char) -> Class {
    match c {
        '\t' | '\n' | '\r' | 'µ' | 'Ω' | '°' | '\u{FEFF}' => Class::Fine,
        _ if c.is_ascii() && !c.is_ascii_control() => Class::Fine,
        _ if c.is_control() => Class::Control { bidi: false },
        _ if is_bidi(c) => Class::Control { bidi: true },
        '\u{FF01}'..='\u{FF5E}' => {
            Class::FullWidth(char::from_u32(c as u32 - 0xFEE0).unwrap_or('?'))
        }
        '¹' => Class::Superscript('1'),
        '²' => Class::Superscript('2'),
        '³' => Class::Superscript('3'),
        '\u{2070}' => Class::Superscript('0'),
        '\u{2074}'..='\u{2079}' => {
            Class::Superscript(char::from_u32(c as u32 - 0x2070 + '0' as u32).unwrap_or('?'))
        }
        '\u{207B}' => Class::Superscript('-'),
        _ => match LOOK_ALIKES.binary_search_by_key(&c, |l| l.c) {
            Ok(i) => Class::LookAlike(&LOOK_ALIKES[i]),
            Err(_) => Class::Foreign,
        },
    }
}

/// Controls that reorder how text is displayed, so that it reads otherwise than it parses.
pub(super) fn is_bidi(c: char) -> bool {
    matches!(
        c,
        '\u{61C}' | '\u{200E}' | '\u{200F}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}'
    )
}

const C0_NAMES: [&str; 32] = [
    "NULL",
    "START OF HEADING",
    "START OF TEXT",
    "END OF TEXT",
    "END OF TRANSMISSION",
    "ENQUIRY",
    "ACKNOWLEDGE",
    "BELL",
    "BACKSPACE",
    "CHARACTER TABULATION",
    "LINE FEED",
    "LINE TABULATION",
    "FORM FEED",
    "CARRIAGE RETURN",
    "SHIFT OUT",
    "SHIFT IN",
    "DATA LINK ESCAPE",
    "DEVICE CONTROL ONE",
    "DEVICE CONTROL TWO",
    "DEVICE CONTROL THREE",
    "DEVICE CONTROL FOUR",
    "NEGATIVE ACKNOWLEDGE",
    "SYNCHRONOUS IDLE",
    "END OF TRANSMISSION BLOCK",
    "CANCEL",
    "END OF MEDIUM",
    "SUBSTITUTE",
    "ESCAPE",
    "INFORMATION SEPARATOR FOUR",
    "INFORMATION SEPARATOR THREE",
    "INFORMATION SEPARATOR TWO",
    "INFORMATION SEPARATOR ONE",
];

/// The name of a control character, as Unicode gives it.
pub(super) fn control_name(c: char) -> &'static str {
    match c {
        '\0'..='\u{1F}' => C0_NAMES[c as usize],
        '\u{7F}' => "DELETE",
        '\u{61C}' => "ARABIC LETTER MARK",
        '\u{200E}' => "LEFT-TO-RIGHT MARK",
        '\u{200F}' => "RIGHT-TO-LEFT MARK",
        '\u{202A}' => "LEFT-TO-RIGHT EMBEDDING",
        '\u{202B}' => "RIGHT-TO-LEFT EMBEDDING",
        '\u{202C}' => "POP DIRECTIONAL FORMATTING",
        '\u{202D}' => "LEFT-TO-RIGHT OVERRIDE",
        '\u{202E}' => "RIGHT-TO-LEFT OVERRIDE",
        '\u{2066}' => "LEFT-TO-RIGHT ISOLATE",
        '\u{2067}' => "RIGHT-TO-LEFT ISOLATE",
        '\u{2068}' => "FIRST STRONG ISOLATE",
        '\u{2069}' => "POP DIRECTIONAL ISOLATE",
        _ => "a C1 control character",
    }
}

/// `U+2126`
pub(super) fn code_point(c: char) -> String {
    format!("U+{:04X}", c as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_are_sorted_for_their_binary_searches() {
        assert!(LOOK_ALIKES.windows(2).all(|w| w[0].c < w[1].c));
        assert!(LATIN_LOOK_ALIKES.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn replacements_fit_in_the_characters_they_replace() {
        let mut checked = 0;
        for l in LOOK_ALIKES {
            if let Parse::As(text) = l.parse {
                assert!(text.len() <= l.c.len_utf8(), "{:?}", l.c);
                checked += 1;
            }
        }
        assert!(checked >= 4);
    }

    #[test]
    fn classes() {
        assert_eq!(classify('a'), Class::Fine);
        assert_eq!(classify('Ω'), Class::Fine);
        assert_eq!(classify('\u{1b}'), Class::Control { bidi: false });
        assert_eq!(classify('\u{9b}'), Class::Control { bidi: false });
        assert_eq!(classify('\u{202E}'), Class::Control { bidi: true });
        assert_eq!(classify('＝'), Class::FullWidth('='));
        assert_eq!(classify('⁴'), Class::Superscript('4'));
        assert!(matches!(classify('\u{2126}'), Class::LookAlike(l) if l.name == "OHM SIGN"));
        assert_eq!(classify('β'), Class::Foreign);
        assert_eq!(latin_look_alike('\u{43E}'), Some('o'));
        assert_eq!(control_name('\u{1b}'), "ESCAPE");
    }
}
