"""The surveillance family: paper 002's pedestrian tracking, activities, camera placement and dual camera."""
