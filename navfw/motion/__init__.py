"""Robot motion models shared by the robot plugins and model-based planners."""
