// Placeholder translation unit until the estimator lands.
