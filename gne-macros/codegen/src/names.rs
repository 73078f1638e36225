//! Names of generated items, derived from the user's names.

/// `car_one` -> `CarOne`, `car1` -> `Car1`.
pub fn camel(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut upper = true;
    for c in name.chars() {
        if c == '_' {
            upper = true;
        } else if upper {
            out.extend(c.to_uppercase());
            upper = false;
        } else {
            out.push(c);
        }
    }
    out
}

/// `car_one` -> `CAR_ONE`.
pub fn upper_snake(name: &str) -> String {
    name.to_uppercase()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases() {
        assert_eq!(camel("car1"), "Car1");
        assert_eq!(camel("my_car"), "MyCar");
        assert_eq!(camel("subject_to"), "SubjectTo");
        assert_eq!(upper_snake("car_1"), "CAR_1");
    }
}
