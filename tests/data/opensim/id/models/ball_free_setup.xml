<?xml version="1.0" encoding="UTF-8"?>
<!-- Made by tests/reference/opensim/id_models.py (version 4.6-2026-06-22-85aaf64, build date 18:15:35 Jun 22 2026). -->
<OpenSimDocument Version="40000">
	<InverseDynamicsTool name="ball_free">
		<results_directory>.</results_directory>
		<model_file>../../ball_free.osim</model_file>
		<forces_to_exclude>All</forces_to_exclude>
		<coordinates_file>ball_free_motion.mot</coordinates_file>
		<lowpass_cutoff_frequency_for_coordinates>-1</lowpass_cutoff_frequency_for_coordinates>
		<output_gen_force_file>ball_free_opensim46.sto</output_gen_force_file>
	</InverseDynamicsTool>
</OpenSimDocument>
