//! A small indenting XML writer over quick-xml, and MJCF number formatting.

use quick_xml::Writer;
use quick_xml::events::{BytesEnd, BytesStart, Event};

/// A number as MJCF text: the shortest decimal that reads back to the same `f64`, no `-0`.
pub(super) fn num(v: f64) -> String {
    if v == 0.0 { "0".into() } else { format!("{v}") }
}

pub(super) fn vec3(v: [f64; 3]) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// A small indenting XML writer over quick-xml (attributes escaped by quick-xml).
pub(super) struct Xml {
    w: Writer<Vec<u8>>,
}

impl Xml {
    pub(super) fn new() -> Self {
        Xml {
            w: Writer::new_with_indent(Vec::new(), b' ', 2),
        }
    }

    fn start<'a>(tag: &'a str, attrs: &'a [(&'a str, String)]) -> BytesStart<'a> {
        BytesStart::new(tag).with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
    }

    pub(super) fn open(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Start(Self::start(tag, attrs)))
            .expect("writing to memory");
    }

    pub(super) fn empty(&mut self, tag: &str, attrs: &[(&str, String)]) {
        self.w
            .write_event(Event::Empty(Self::start(tag, attrs)))
            .expect("writing to memory");
    }

    pub(super) fn close(&mut self, tag: &str) {
        self.w
            .write_event(Event::End(BytesEnd::new(tag)))
            .expect("writing to memory");
    }

    pub(super) fn finish(self) -> String {
        let mut s = String::from_utf8(self.w.into_inner()).expect("quick-xml writes UTF-8");
        s.push('\n');
        s
    }
}
