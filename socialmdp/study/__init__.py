"""The paper's human study in a browser: a static jsPsych experiment, a pilot server, the ratings back."""
