//! `def NAME { … }` stores a token range; `use NAME` runs it there, at most
//! `MAX_USE_DEPTH` deep and within the budget of statements, counted before
//! it runs.

use super::{Args, Def, Reader, Result, MAX_USE_DEPTH};
use crate::statements;
use crate::Note;

impl Reader<'_> {
    pub(super) fn def(&mut self, stmt: usize) -> Result<()> {
        let name_tok = self.next_tok(stmt, "a name (def NAME { ... })")?;
        let name = self.toks[name_tok].text.clone();
        let mut chars = name.chars();
        let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic())
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '.' || c == '_');
        let expected = "a name: a letter, then letters, digits, '.' or '_'";
        if !ok {
            return Err(self.bad(
                name_tok,
                format!("def: '{name}' is not a name (a letter, then letters, digits, '.' or '_')"),
                expected,
            ));
        }
        if statements::lookup(&name).is_some() {
            return Err(self.bad(
                name_tok,
                format!("def: '{name}' is a keyword and cannot be a name"),
                expected,
            ));
        }
        if let Some(old) = self.defs.get(&name) {
            let o = &self.toks[old.name_tok];
            let (line, col) = (o.line, o.col);
            let mut e = self.bad(
                name_tok,
                format!(
                    "def {name}: already defined at {}:{line}:{col} (redefinition is an error)",
                    self.file
                ),
                "a new name",
            );
            e.notes.insert(
                0,
                Note {
                    file: self.file.to_string(),
                    line,
                    column: col,
                    message: format!("'{name}' was first defined here"),
                },
            );
            return Err(e);
        }
        let brace = self.next_tok(stmt, "'{'")?;
        if self.toks[brace].text != "{" {
            let found = self.toks[brace].text.clone();
            return Err(self.bad(
                brace,
                format!("def {name}: expected '{{', got '{found}'"),
                "'{'",
            ));
        }
        let start = self.pos;
        while self.pos < self.end && self.toks[self.pos].text != "}" {
            if self.toks[self.pos].text == "{" {
                return Err(self.bad(
                    self.pos,
                    format!(
                        "def {name}: '{{' inside its body (braces do not nest: the body ends \
                         at the first '}}')"
                    ),
                    "'}'",
                ));
            }
            self.pos += 1;
        }
        if self.pos >= self.end {
            let place = if self.uses.is_empty() {
                "end of file"
            } else {
                "end of the definition"
            };
            return Err(self.error(
                brace,
                format!("def {name}: no '}}' closes this '{{' (the {place} came first)"),
                "'}'",
                place,
            ));
        }
        let body = start..self.pos;
        self.pos += 1; // the '}'
        self.defs.insert(name, Def { name_tok, body });
        Ok(())
    }

    pub(super) fn use_macro(&mut self, a: &Args) -> Result<()> {
        let name_tok = a.tok[0];
        let name = self.toks[name_tok].text.clone();
        let Some(def) = self.defs.get(&name) else {
            let names: Vec<&str> = self.defs.keys().map(String::as_str).collect();
            let hint = match statements::nearest_word(&name, &names) {
                Some(s) => format!(" (did you mean '{s}'?)"),
                None => String::new(),
            };
            return Err(self.bad(
                name_tok,
                format!("use: no definition named '{name}' before this use{hint}"),
                "the name of a preceding def",
            ));
        };
        if self.uses.len() >= MAX_USE_DEPTH {
            return Err(self.bad(
                a.stmt,
                format!(
                    "use {name}: more than {MAX_USE_DEPTH} nested uses (a definition that uses \
                     itself?)"
                ),
                format!("at most {MAX_USE_DEPTH} nested uses"),
            ));
        }
        let body = def.body.clone();
        let words = self.expansion_words(&name);
        if self.statements.saturating_add(words) > self.limits.statements {
            return Err(self.bad(
                a.stmt,
                format!(
                    "use {name}: its expansion runs {} words, more than the budget of {} \
                     statements a scene executes (each 'use' runs its definition's statements \
                     again)",
                    if words == u64::MAX {
                        "more than 2^64".to_string()
                    } else {
                        words.to_string()
                    },
                    self.limits.statements
                ),
                format!("at most {} statements", self.limits.statements),
            ));
        }
        self.uses.push(a.stmt);
        self.run(body)?;
        self.uses.pop();
        Ok(())
    }

    /// How many words one `use name` runs: the words of its body, each
    /// `use` in it replaced by that definition's expansion (an upper bound
    /// of the statements it executes; every statement has a word).
    /// Counted without recursion (a chain of a million definitions is
    /// fine) and remembered once every name in it is defined; a definition
    /// that uses itself counts once (the nesting limit stops it).
    fn expansion_words(&mut self, name: &str) -> u64 {
        struct Frame {
            name: String,
            at: usize,
            end: usize,
            words: u64,
            complete: bool,
        }
        let frame = |r: &Self, name: &str| {
            let body = &r.defs[name].body;
            Frame {
                name: name.to_string(),
                at: body.start,
                end: body.end,
                words: body.len() as u64,
                complete: true,
            }
        };
        if let Some(&(words, true)) = self.expansion.get(name) {
            return words;
        }
        let mut stack = vec![frame(self, name)];
        loop {
            let top = stack.last_mut().expect("not empty");
            if top.at >= top.end {
                let done = stack.pop().expect("not empty");
                self.expansion
                    .insert(done.name.clone(), (done.words, done.complete));
                match stack.last_mut() {
                    Some(parent) => {
                        parent.words = parent.words.saturating_add(done.words);
                        parent.complete &= done.complete;
                        continue;
                    }
                    None => return done.words,
                }
            }
            let i = top.at;
            top.at += 1;
            if self.toks[i].text != "use" || i + 1 >= top.end {
                continue;
            }
            let child = &self.toks[i + 1].text;
            if stack.iter().any(|f| &f.name == child) || !self.defs.contains_key(child) {
                stack.last_mut().expect("not empty").complete = false;
                continue;
            }
            if let Some(&(words, true)) = self.expansion.get(child) {
                let top = stack.last_mut().expect("not empty");
                top.words = top.words.saturating_add(words);
                continue;
            }
            let child = child.clone();
            let f = frame(self, &child);
            stack.push(f);
        }
    }
}
