#pragma once
// The model's errors: AssetError (a file, element or JSON path and the rule broken) and
// ModelError (an impossible request).
#include <stdexcept>
#include <string>

namespace sylva::model {

// Thrown when an asset (element set, rule set) breaks a rule. The message names the file,
// the element or field, and the rule, so that whoever made the asset can fix it.
class AssetError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Thrown when a request to the model cannot be met (for example more trees than fit the
// planting area). The message says what and why.
class ModelError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace sylva::model
