//! Scene parameters: `param(NAME, DEFAULT)` in a script, `--set NAME=VALUE`
//! on the command line.

use std::collections::BTreeMap;

/// A parameter's value; its type is the default's.
#[derive(Clone, Debug, PartialEq)]
pub enum ParamValue {
    Float(f64),
    Int(i64),
    Bool(bool),
    Text(String),
}

impl ParamValue {
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Float(_) => "a number",
            ParamValue::Int(_) => "an integer",
            ParamValue::Bool(_) => "a boolean",
            ParamValue::Text(_) => "a string",
        }
    }

    /// Parses a `--set` value as the same type as `self` (the default).
    pub fn parse_like(&self, text: &str) -> Result<ParamValue, String> {
        let t = text.trim();
        match self {
            ParamValue::Float(_) => match t.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(ParamValue::Float(x)),
                Ok(_) => Err(format!("\"{t}\" is not a finite number")),
                Err(_) => Err(format!("\"{t}\" is not a number")),
            },
            ParamValue::Int(_) => t
                .parse::<i64>()
                .map(ParamValue::Int)
                .map_err(|_| format!("\"{t}\" is not an integer")),
            ParamValue::Bool(_) => match t {
                "true" => Ok(ParamValue::Bool(true)),
                "false" => Ok(ParamValue::Bool(false)),
                _ => Err(format!("\"{t}\" is not true or false")),
            },
            ParamValue::Text(_) => Ok(ParamValue::Text(text.to_string())),
        }
    }

    pub fn to_json(&self) -> serde_json::Value {
        match self {
            ParamValue::Float(x) => serde_json::json!(x),
            ParamValue::Int(x) => serde_json::json!(x),
            ParamValue::Bool(x) => serde_json::json!(x),
            ParamValue::Text(x) => serde_json::json!(x),
        }
    }
}

impl std::fmt::Display for ParamValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ParamValue::Float(x) => write!(f, "{x}"),
            ParamValue::Int(x) => write!(f, "{x}"),
            ParamValue::Bool(x) => write!(f, "{x}"),
            ParamValue::Text(x) => write!(f, "{x}"),
        }
    }
}

/// One declared parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    pub name: String,
    pub default: ParamValue,
    pub value: ParamValue,
    /// The script line of the declaration.
    pub line: usize,
}

/// The parameters a script declared, in declaration order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Params(pub Vec<Param>);

impl Params {
    pub fn get(&self, name: &str) -> Option<&ParamValue> {
        self.0.iter().find(|p| p.name == name).map(|p| &p.value)
    }

    pub fn to_json(&self) -> serde_json::Value {
        let map: serde_json::Map<String, serde_json::Value> = self
            .0
            .iter()
            .map(|p| (p.name.clone(), p.value.to_json()))
            .collect();
        serde_json::Value::Object(map)
    }
}

/// `--set` overrides, by name.
pub type Overrides = BTreeMap<String, String>;

/// Parses `NAME=VALUE` pairs.
pub fn parse_overrides(pairs: &[String]) -> Result<Overrides, String> {
    let mut map = Overrides::new();
    for pair in pairs {
        let Some((name, value)) = pair.split_once('=') else {
            return Err(format!("--set {pair}: expected NAME=VALUE"));
        };
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("--set {pair}: the name is empty"));
        }
        map.insert(name.to_string(), value.to_string());
    }
    Ok(map)
}
