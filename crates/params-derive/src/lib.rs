//! `#[derive(Params)]` and `#[derive(Choice)]` for `sdu-params`.
//!
//! Why a derive: each parameter is declared once — its field, with the unit, the allowed
//! range, the source of the default and the doc comment — and the schema, the key paths,
//! the validation and the printed documentation all come from that one declaration. A
//! declaration that lacks a doc, a unit or a source, or whose range does not parse, is a
//! compile error, not a gap found later.
//!
//! Field attributes, `#[param(...)]`:
//! - `unit = "m"` (`"-"` for a dimensionless number), `range = "(0, 1]"` (interval notation:
//!   `[`/`]` closed, `(`/`)` open ends), `source = "thesis Table 4.7"` — required on a number;
//!   a `bool` or a `choice` field takes only `source`.
//! - `key = "motor.voltage_v"`: the key relative to the parent (default: the field name);
//!   `key = ""` mounts a group's fields directly in the parent's table.
//! - `group`: the field is itself a `Params` struct; `choice`: a `Choice` enum.
//! - `renamed_from = "old.full.key"` (repeatable): keys users may still write.
//! - `skip`: not a parameter (computed or runtime state).
//!
//! Generated beside the schema: `THESIS` (the defaults) and the typed keys, a struct
//! `<Name>Keys` with one `sdu_params::Key` per leaf field and the group's `Keys` per group
//! field, under the Rust field names (`Name::KEYS.oleo.outer_radius_m`).
//!
//! Integer fields are any of the primitive integer types (the value must be whole and fit),
//! or an `f64` marked `#[param(integer)]` (a whole number the model computes with as a real).

use proc_macro::TokenStream;
use proc_macro2::{Span, TokenStream as TokenStream2};
use quote::{format_ident, quote};
use syn::{Data, DeriveInput, Error, Fields, LitStr, Type, parse_macro_input};

/// Derive `sdu_params::Params` and `sdu_params::Schema` for a struct with named fields.
#[proc_macro_derive(Params, attributes(param))]
pub fn derive_params(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    match params(&input) {
        Ok(t) => t.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// Derive `sdu_params::Choice` for an enum of unit variants. A variant's name is its
/// identifier in kebab case (`OnOffSkyhook` → `on-off-skyhook`) unless
/// `#[choice(name = "...")]` says otherwise; the variant's doc comment is its description.
#[proc_macro_derive(Choice, attributes(choice))]
pub fn derive_choice(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    match choice(&input) {
        Ok(t) => t.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

#[derive(Default)]
struct FieldAttrs {
    unit: Option<String>,
    range: Option<(String, Span)>,
    source: Option<String>,
    key: Option<String>,
    default: Option<syn::Expr>,
    renamed_from: Vec<String>,
    group: bool,
    choice: bool,
    integer: bool,
    skip: bool,
}

/// A doc comment as people read it. Doc comments write a unit's brackets and a placeholder's
/// angle brackets escaped, `\[m\]` and `\<name\>`, so that rustdoc reads no link or tag
/// (scripts/fix-doc-brackets.py); rustdoc renders them plain, and so does the schema (`sdu config
/// schema`, `config show`).
fn unescape_doc(line: &str) -> String {
    line.replace("\\[", "[")
        .replace("\\]", "]")
        .replace("\\<", "<")
        .replace("\\>", ">")
}

fn doc_of(attrs: &[syn::Attribute]) -> String {
    let mut parts = Vec::new();
    for a in attrs {
        if !a.path().is_ident("doc") {
            continue;
        }
        if let syn::Meta::NameValue(nv) = &a.meta
            && let syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) = &nv.value
        {
            let line = s.value();
            let line = line.trim();
            if !line.is_empty() {
                parts.push(unescape_doc(line));
            }
        }
    }
    parts.join(" ")
}

fn field_attrs(field: &syn::Field) -> syn::Result<FieldAttrs> {
    let mut out = FieldAttrs::default();
    for a in &field.attrs {
        if !a.path().is_ident("param") {
            continue;
        }
        a.parse_nested_meta(|m| {
            let text = |m: &syn::meta::ParseNestedMeta| -> syn::Result<String> {
                Ok(m.value()?.parse::<LitStr>()?.value())
            };
            if m.path.is_ident("unit") {
                out.unit = Some(text(&m)?);
            } else if m.path.is_ident("range") {
                let lit: LitStr = m.value()?.parse()?;
                out.range = Some((lit.value(), lit.span()));
            } else if m.path.is_ident("source") {
                out.source = Some(text(&m)?);
            } else if m.path.is_ident("key") {
                out.key = Some(text(&m)?);
            } else if m.path.is_ident("default") {
                out.default = Some(m.value()?.parse::<syn::Expr>()?);
            } else if m.path.is_ident("renamed_from") {
                out.renamed_from.push(text(&m)?);
            } else if m.path.is_ident("group") {
                out.group = true;
            } else if m.path.is_ident("choice") {
                out.choice = true;
            } else if m.path.is_ident("integer") {
                out.integer = true;
            } else if m.path.is_ident("skip") {
                out.skip = true;
            } else {
                return Err(m.error(
                    "unknown param attribute; allowed: unit, range, source, default, key, renamed_from, group, choice, integer, skip",
                ));
            }
            Ok(())
        })?;
    }
    Ok(out)
}

/// Parse interval notation `[a, b]`, `(a, b]`, `[a, b)`, `(a, b)` into
/// `(min, min_exclusive, max, max_exclusive)`.
fn parse_range(text: &str, span: Span) -> syn::Result<(f64, bool, f64, bool)> {
    let err = |why: &str| {
        Error::new(
            span,
            format!("range {text:?}: {why}; write e.g. \"(0, 1]\" or \"[-10, 10]\""),
        )
    };
    let t = text.trim();
    let min_exclusive = match t.chars().next() {
        Some('[') => false,
        Some('(') => true,
        _ => return Err(err("must start with [ or (")),
    };
    let max_exclusive = match t.chars().last() {
        Some(']') => false,
        Some(')') => true,
        _ => return Err(err("must end with ] or )")),
    };
    let inner = &t[1..t.len() - 1];
    let Some((a, b)) = inner.split_once(',') else {
        return Err(err("needs two bounds separated by a comma"));
    };
    let num = |s: &str| -> syn::Result<f64> {
        let s = s.trim().replace('_', "");
        s.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| err(&format!("bound `{s}` is not a finite number")))
    };
    let (min, max) = (num(a)?, num(b)?);
    if min > max || (min == max && (min_exclusive || max_exclusive)) {
        return Err(err("the interval is empty"));
    }
    Ok((min, min_exclusive, max, max_exclusive))
}

/// Whether the struct says `#[param(defaults_per_use)]`: its fields carry no defaults and
/// each use of it as a group gives its value (one struct, several tables).
fn struct_per_use(attrs: &[syn::Attribute]) -> syn::Result<bool> {
    let mut per_use = false;
    for a in attrs {
        if !a.path().is_ident("param") {
            continue;
        }
        a.parse_nested_meta(|m| {
            if m.path.is_ident("defaults_per_use") {
                per_use = true;
                Ok(())
            } else {
                Err(m.error("unknown struct attribute; allowed: defaults_per_use"))
            }
        })?;
    }
    Ok(per_use)
}

/// A literal number, possibly negated (`0.7`, `-10`, `5e6`), as an `f64`.
fn literal_number(e: &syn::Expr) -> Option<f64> {
    match e {
        syn::Expr::Lit(syn::ExprLit { lit, .. }) => match lit {
            syn::Lit::Float(f) => f.base10_parse::<f64>().ok(),
            syn::Lit::Int(i) => i.base10_parse::<f64>().ok(),
            _ => None,
        },
        syn::Expr::Unary(syn::ExprUnary {
            op: syn::UnOp::Neg(_),
            expr,
            ..
        }) => literal_number(expr).map(|v| -v),
        syn::Expr::Group(g) => literal_number(&g.expr),
        syn::Expr::Paren(p) => literal_number(&p.expr),
        _ => None,
    }
}

/// The range check of a number's default: a literal is checked here (the error points at
/// it), any other expression by a constant assertion (a compile error all the same).
fn default_check(
    default: &syn::Expr,
    what: &str,
    range_text: &str,
    (min, min_ex, max, max_ex): (f64, bool, f64, bool),
    real: bool,
) -> syn::Result<TokenStream2> {
    if let Some(v) = literal_number(default) {
        let inside =
            (if min_ex { v > min } else { v >= min }) && (if max_ex { v < max } else { v <= max });
        if !inside {
            return Err(Error::new_spanned(
                default,
                format!("the default {v} is outside the declared range {range_text}"),
            ));
        }
        if !real && (v.abs() >= 9.0e15 || (v as i64) as f64 != v) {
            return Err(Error::new_spanned(
                default,
                format!("the default {v} of a whole-number parameter is not whole"),
            ));
        }
    }
    let message = format!("the default of `{what}` is outside its declared range {range_text}");
    let lo = if min_ex {
        quote! { v > #min }
    } else {
        quote! { v >= #min }
    };
    let hi = if max_ex {
        quote! { v < #max }
    } else {
        quote! { v <= #max }
    };
    Ok(quote! {
        const _: () = {
            #[allow(clippy::unnecessary_cast)]
            let v = (#default) as f64;
            ::core::assert!(#lo && #hi, #message);
        };
    })
}

enum Class {
    Real,
    /// An `f64` field that holds a whole number (`#[param(integer)]`).
    WholeReal,
    Integer,
    Boolean,
    Choice,
    Group,
}

fn type_ident(ty: &Type) -> Option<String> {
    match ty {
        Type::Path(p) if p.qself.is_none() => p.path.segments.last().map(|s| s.ident.to_string()),
        _ => None,
    }
}

fn classify(ty: &Type, a: &FieldAttrs) -> Option<Class> {
    if a.group {
        return Some(Class::Group);
    }
    if a.choice {
        return Some(Class::Choice);
    }
    match type_ident(ty)?.as_str() {
        "f64" if a.integer => Some(Class::WholeReal),
        "f64" => Some(Class::Real),
        "bool" => Some(Class::Boolean),
        "u8" | "u16" | "u32" | "u64" | "usize" | "i8" | "i16" | "i32" | "i64" | "isize" => {
            Some(Class::Integer)
        }
        _ => None,
    }
}

fn params(input: &DeriveInput) -> syn::Result<TokenStream2> {
    let name = &input.ident;
    let Data::Struct(data) = &input.data else {
        return Err(Error::new_spanned(
            name,
            "Params can be derived for structs only",
        ));
    };
    let Fields::Named(named) = &data.fields else {
        return Err(Error::new_spanned(name, "Params needs named fields"));
    };
    let (impl_g, ty_g, where_g) = input.generics.split_for_impl();
    let mut decls = Vec::new();
    let mut gets = Vec::new();
    let mut sets = Vec::new();
    let mut children = Vec::new();
    let mut children_mut = Vec::new();
    let mut index = 0usize;
    let per_use = struct_per_use(&input.attrs)?;
    // The initialisers of `THESIS` and the compile-time range checks of the defaults.
    let mut inits = Vec::new();
    let mut checks = Vec::new();
    // The fields of the typed keys struct (`<Name>Keys`) and their initialisers.
    let mut key_fields = Vec::new();
    let mut key_inits = Vec::new();
    for f in &named.named {
        let a = field_attrs(f)?;
        let ident = f
            .ident
            .as_ref()
            .ok_or_else(|| Error::new_spanned(f, "unnamed field"))?;
        if !a.group {
            match (&a.default, per_use) {
                (Some(d), false) => inits.push(quote! { #ident: #d }),
                (None, false) => {
                    return Err(Error::new_spanned(
                        ident,
                        "every field needs `default = …`, its thesis value (or mark the struct `#[param(defaults_per_use)]`)",
                    ));
                }
                (Some(d), true) => {
                    return Err(Error::new_spanned(
                        d,
                        "a `#[param(defaults_per_use)]` struct takes its defaults where it is used (`#[param(group, default = …)]`), not on its fields",
                    ));
                }
                (None, true) => {}
            }
        }
        if a.skip {
            if a.unit.is_some() || a.range.is_some() || a.source.is_some() {
                return Err(Error::new_spanned(
                    ident,
                    "a skipped field takes only `default` (it is no parameter: no unit, range or source)",
                ));
            }
            continue;
        }
        let fname = ident.to_string();
        let key = a.key.clone().unwrap_or_else(|| fname.clone());
        let doc = doc_of(&f.attrs);
        if doc.is_empty() {
            return Err(Error::new_spanned(
                ident,
                "every parameter needs a doc comment (what the value means)",
            ));
        }
        let ty = &f.ty;
        let class = classify(ty, &a).ok_or_else(|| {
            Error::new_spanned(
                ty,
                "a parameter is f64, an integer, bool, `#[param(choice)]` or `#[param(group)]` (or `#[param(skip)]`)",
            )
        })?;
        let renamed = &a.renamed_from;
        let i = index;
        index += 1;
        if matches!(class, Class::Group) {
            let kdoc = format!("The keys of `{fname}`: {doc}");
            key_fields.push(quote! {
                #[doc = #kdoc]
                pub #ident: <#ty as ::sdu_params::Schema>::Keys
            });
            key_inits.push(quote! { #ident: <#ty>::__keys_at(prefix.child(#key)) });
        } else {
            let kdoc = format!("The key of `{fname}`: {doc}");
            key_fields.push(quote! {
                #[doc = #kdoc]
                pub #ident: ::sdu_params::Key
            });
            key_inits.push(quote! {
                #ident: ::sdu_params::Key::new(
                    prefix.child(#key),
                    &<Self as ::sdu_params::Schema>::FIELDS[#i],
                )
            });
        }
        let leaf = |kind: TokenStream2,
                    range: TokenStream2,
                    unit: String|
         -> syn::Result<TokenStream2> {
            let source = a.source.clone().filter(|s| !s.trim().is_empty()).ok_or_else(|| {
                Error::new_spanned(
                    ident,
                    "every parameter needs `source = \"...\"` (thesis section, datasheet, standard, or \"assumed: why\")",
                )
            })?;
            Ok(quote! {
                ::sdu_params::Item::Leaf(::sdu_params::Leaf {
                    unit: #unit,
                    kind: #kind,
                    range: #range,
                    source: #source,
                })
            })
        };
        let item = match class {
            Class::Group => {
                if a.unit.is_some() || a.range.is_some() || a.source.is_some() {
                    return Err(Error::new_spanned(
                        ident,
                        "a group takes no unit, range or source (its fields do)",
                    ));
                }
                match &a.default {
                    Some(d) => inits.push(quote! { #ident: #d }),
                    None => inits.push(quote! { #ident: <#ty>::THESIS }),
                }
                children.push(quote! { #i => ::core::option::Option::Some(&self.#ident) });
                children_mut.push(quote! { #i => ::core::option::Option::Some(&mut self.#ident) });
                quote! { ::sdu_params::Item::Group(<#ty as ::sdu_params::Schema>::FIELDS) }
            }
            Class::Real | Class::Integer | Class::WholeReal => {
                let unit = a.unit.clone().ok_or_else(|| {
                    Error::new_spanned(
                        ident,
                        "a number needs `unit = \"...\"` (\"-\" if dimensionless)",
                    )
                })?;
                let (rt, span) = a
                    .range
                    .clone()
                    .ok_or_else(|| Error::new_spanned(ident, "a number needs `range = \"...\"`"))?;
                let (min, min_ex, max, max_ex) = parse_range(&rt, span)?;
                if let Some(d) = &a.default {
                    checks.push(default_check(
                        d,
                        &format!("{name}.{fname}"),
                        &rt,
                        (min, min_ex, max, max_ex),
                        matches!(class, Class::Real),
                    )?);
                }
                let range = quote! {
                    ::sdu_params::Range {
                        min: #min,
                        min_exclusive: #min_ex,
                        max: #max,
                        max_exclusive: #max_ex,
                    }
                };
                if matches!(class, Class::Real) {
                    gets.push(quote! { #i => ::core::option::Option::Some(::sdu_params::Value::Real(self.#ident)) });
                    sets.push(quote! {
                        #i => match value {
                            ::sdu_params::Value::Real(v) => { self.#ident = v; Ok(()) }
                            _ => Err(::sdu_params::ValueError::WrongKind),
                        }
                    });
                    leaf(quote! { ::sdu_params::Kind::Real }, range, unit)?
                } else if matches!(class, Class::WholeReal) {
                    // A fraction built in code shows as a real, which the integer kind refuses.
                    gets.push(quote! {
                        #i => ::core::option::Option::Some(::sdu_params::Value::whole_or_real(self.#ident))
                    });
                    sets.push(quote! {
                        #i => match value {
                            ::sdu_params::Value::Integer(v) => { self.#ident = v as f64; Ok(()) }
                            _ => Err(::sdu_params::ValueError::WrongKind),
                        }
                    });
                    leaf(quote! { ::sdu_params::Kind::Integer }, range, unit)?
                } else {
                    gets.push(quote! {
                        #i => ::core::option::Option::Some(::sdu_params::Value::Integer(self.#ident as i64))
                    });
                    sets.push(quote! {
                        #i => match value {
                            ::sdu_params::Value::Integer(v) => {
                                self.#ident = <#ty as ::core::convert::TryFrom<i64>>::try_from(v)
                                    .map_err(|_| ::sdu_params::ValueError::DoesNotFit)?;
                                Ok(())
                            }
                            _ => Err(::sdu_params::ValueError::WrongKind),
                        }
                    });
                    leaf(quote! { ::sdu_params::Kind::Integer }, range, unit)?
                }
            }
            Class::Boolean | Class::Choice => {
                if a.range.is_some() {
                    return Err(Error::new_spanned(
                        ident,
                        "a bool or choice takes no range (its names are its values)",
                    ));
                }
                let unit = a.unit.clone().unwrap_or_else(|| "-".into());
                if matches!(class, Class::Boolean) {
                    gets.push(quote! { #i => ::core::option::Option::Some(::sdu_params::Value::Boolean(self.#ident)) });
                    sets.push(quote! {
                        #i => match value {
                            ::sdu_params::Value::Boolean(v) => { self.#ident = v; Ok(()) }
                            _ => Err(::sdu_params::ValueError::WrongKind),
                        }
                    });
                    leaf(
                        quote! { ::sdu_params::Kind::Boolean },
                        quote! { ::sdu_params::Range::closed(0.0, 1.0) },
                        unit,
                    )?
                } else {
                    gets.push(quote! {
                        #i => ::core::option::Option::Some(::sdu_params::Value::Choice(::sdu_params::Choice::index(self.#ident)))
                    });
                    sets.push(quote! {
                        #i => match value {
                            ::sdu_params::Value::Choice(v) => {
                                self.#ident = <#ty as ::sdu_params::Choice>::from_index(v)
                                    .ok_or(::sdu_params::ValueError::DoesNotFit)?;
                                Ok(())
                            }
                            _ => Err(::sdu_params::ValueError::WrongKind),
                        }
                    });
                    leaf(
                        quote! { ::sdu_params::Kind::Choice(<#ty as ::sdu_params::Choice>::NAMES) },
                        quote! {
                            ::sdu_params::Range::closed(
                                0.0,
                                (<#ty as ::sdu_params::Choice>::NAMES.len() - 1) as f64,
                            )
                        },
                        unit,
                    )?
                }
            }
        };
        decls.push(quote! {
            ::sdu_params::Field {
                name: #fname,
                key: #key,
                doc: #doc,
                item: #item,
                renamed_from: &[#(#renamed),*],
            }
        });
    }
    let thesis = if per_use {
        quote! {}
    } else {
        quote! {
            impl #impl_g #name #ty_g #where_g {
                /// The thesis unit's values: each field's `#[param(default = …)]` (the
                /// sources are in the schema, `Schema::FIELDS`).
                #[allow(dead_code)] // a struct used only inside a larger tree
                pub const THESIS: Self = Self { #(#inits),* };
            }
            #(#checks)*
        }
    };
    let vis = &input.vis;
    let keys_name = format_ident!("{}Keys", name);
    let keys_doc = format!(
        "The typed keys of [`{name}`]'s fields, under their Rust names (`{name}::KEYS`): a misspelt key does not compile."
    );
    Ok(quote! {
        #thesis
        #[doc = #keys_doc]
        #[derive(Clone, Copy, Debug)]
        #vis struct #keys_name {
            #(#key_fields,)*
        }
        impl #impl_g #name #ty_g #where_g {
            /// The typed keys of the fields, rooted at this struct (a tree that mounts it
            /// elsewhere has its own `KEYS` with the full paths).
            #[allow(dead_code)] // a struct used only inside a larger tree
            pub const KEYS: #keys_name = Self::__keys_at(::sdu_params::KeyPath::ROOT);
            /// The typed keys of the fields below `prefix` (how a parent builds its keys).
            #[doc(hidden)]
            #[allow(dead_code, unused_variables)] // a struct without fields
            pub const fn __keys_at(prefix: ::sdu_params::KeyPath) -> #keys_name {
                #keys_name { #(#key_inits,)* }
            }
        }
        impl #impl_g ::sdu_params::Schema for #name #ty_g #where_g {
            const FIELDS: &'static [::sdu_params::Field] = &[#(#decls),*];
            type Keys = #keys_name;
        }
        impl #impl_g ::sdu_params::Params for #name #ty_g #where_g {
            fn fields(&self) -> &'static [::sdu_params::Field] {
                <Self as ::sdu_params::Schema>::FIELDS
            }
            #[allow(clippy::match_single_binding, unreachable_patterns)] // a struct without leaves or groups
            fn get(&self, index: usize) -> ::core::option::Option<::sdu_params::Value> {
                match index {
                    #(#gets,)*
                    _ => ::core::option::Option::None,
                }
            }
            #[allow(clippy::match_single_binding, unreachable_patterns, unused_variables)] // as above
            fn set(
                &mut self,
                index: usize,
                value: ::sdu_params::Value,
            ) -> ::core::result::Result<(), ::sdu_params::ValueError> {
                match index {
                    #(#sets,)*
                    _ => Err(::sdu_params::ValueError::NotALeaf),
                }
            }
            #[allow(clippy::match_single_binding, unreachable_patterns)] // as above
            fn child(&self, index: usize) -> ::core::option::Option<&dyn ::sdu_params::Params> {
                match index {
                    #(#children,)*
                    _ => ::core::option::Option::None,
                }
            }
            #[allow(clippy::match_single_binding, unreachable_patterns)] // as above
            fn child_mut(&mut self, index: usize) -> ::core::option::Option<&mut dyn ::sdu_params::Params> {
                match index {
                    #(#children_mut,)*
                    _ => ::core::option::Option::None,
                }
            }
        }
    })
}

fn kebab(ident: &str) -> String {
    let mut out = String::new();
    for (i, c) in ident.chars().enumerate() {
        if c.is_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.extend(c.to_lowercase());
        } else {
            out.push(c);
        }
    }
    out
}

fn choice(input: &DeriveInput) -> syn::Result<TokenStream2> {
    let name = &input.ident;
    let Data::Enum(data) = &input.data else {
        return Err(Error::new_spanned(
            name,
            "Choice can be derived for enums only",
        ));
    };
    let mut names = Vec::new();
    let mut docs = Vec::new();
    let mut to_index = Vec::new();
    let mut from_index = Vec::new();
    for (i, v) in data.variants.iter().enumerate() {
        if !matches!(v.fields, Fields::Unit) {
            return Err(Error::new_spanned(v, "a Choice variant carries no data"));
        }
        let mut n = kebab(&v.ident.to_string());
        for a in &v.attrs {
            if a.path().is_ident("choice") {
                a.parse_nested_meta(|m| {
                    if m.path.is_ident("name") {
                        n = m.value()?.parse::<LitStr>()?.value();
                        Ok(())
                    } else {
                        Err(m.error("unknown choice attribute; allowed: name"))
                    }
                })?;
            }
        }
        let doc = doc_of(&v.attrs);
        if doc.is_empty() {
            return Err(Error::new_spanned(
                &v.ident,
                "every choice needs a doc comment",
            ));
        }
        let vi = &v.ident;
        names.push(n);
        docs.push(doc);
        to_index.push(quote! { #name::#vi => #i });
        from_index.push(quote! { #i => ::core::option::Option::Some(#name::#vi) });
    }
    if names.len() < 2 {
        return Err(Error::new_spanned(
            name,
            "a Choice needs at least two variants",
        ));
    }
    Ok(quote! {
        impl ::sdu_params::Choice for #name {
            const NAMES: &'static [&'static str] = &[#(#names),*];
            const DOCS: &'static [&'static str] = &[#(#docs),*];
            fn index(self) -> usize {
                match self { #(#to_index,)* }
            }
            fn from_index(index: usize) -> ::core::option::Option<Self> {
                match index {
                    #(#from_index,)*
                    _ => ::core::option::Option::None,
                }
            }
        }
    })
}
