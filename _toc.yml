format: jb-book
root: book/index
chapters:
  - file: book/01_introduction
  - file: book/02_shake_table_model
  - file: book/03_pd_design
  - file: book/04_coulomb_friction
  - file: book/05_describing_functions
  - file: book/06_harmonics_in_noise
  - file: book/07_feedforward_design
  - file: book/08_results
  - file: book/09_reproducing_the_paper
  - file: book/10_beyond_the_paper
  - file: book/11_interactive_lab
  - file: book/12_replaying_an_earthquake
  - file: book/13_a_real_table
  - file: book/14_measuring_on_a_real_table
  - file: book/instructors_guide
  - file: book/api_reference
    sections:
      - file: book/api_reference_model
      - file: book/api_reference_friction
      - file: book/api_reference_simulation
      - file: book/api_reference_analysis
      - file: book/api_reference_tuning
      - file: book/api_reference_reproduction
      - file: book/api_reference_studies
      - file: book/api_reference_earthquakes
      - file: book/api_reference_figures
      - file: book/api_reference_data
      - file: book/api_reference_lab
  - file: book/bibliography
