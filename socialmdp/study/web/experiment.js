/* The experiment: consent, instructions, preloading, one socialmdp-video-steps trial per video of the
 * participant's list, then the answers saved as one CSV. The study itself (videos, lists, scale, how to
 * save) is in config.js, written by `socialmdp study`; the wording of the question is QUESTION below.
 *
 * The link names the participant: index.html?participant=P001 (or PROLIFIC_PID=..., or JATOS's worker id);
 * &list=K chooses a list, else the id's hash does (the same rule as socialmdp.study.design.list_of).
 */
(function () {
  "use strict";

  const study = window.SOCIALMDP_STUDY;
  const ID = /^[A-Za-z0-9_-]{1,64}$/;

  const QUESTION = {
    prompt: "How confident are you, right now, that the video shows each of these? Rate each robot.",
    socials: [
      { name: "cooperation", label: "Cooperation", help: "it helps the other robot reach its goal" },
      { name: "conflict", label: "Conflict", help: "it works against the other robot's goal" },
      { name: "competition", label: "Competition", help: "it races the other robot for a goal only one can reach" },
      { name: "coercion", label: "Coercion", help: "it forces the other robot to give up its goal" },
      { name: "exchange", label: "Exchange", help: "it helps the other robot so that it helps in return" },
      { name: "neutral", label: "None of these", help: "it pursues its own goal and ignores the other robot" },
    ],
    goal_prompt: "Its physical goal: which object to which place?",
    goal_labels: {},
    choose: "choose...",
    robot_names: { yellow: "Yellow robot", red: "Red robot" },
    scale: { min: study.scale.min, max: study.scale.max, min_label: "not at all", max_label: "certain" },
    play: "Play the video",
    video_word: "Video",
    after_step: "Paused after step",
    continue: "Continue",
    need_rating: "rate at least one interaction above 0",
    need_goal: "choose its physical goal",
  };

  function fnv1a(text) {
    let h = 0x811c9dc5;
    for (const byte of new TextEncoder().encode(text)) {
      h = Math.imul(h ^ byte, 0x01000193) >>> 0;
    }
    return h >>> 0;
  }

  function participantId(params) {
    if (window.jatos && jatos.workerId !== undefined) return `jatos-${jatos.workerId}`;
    return params.get("participant") || params.get("PROLIFIC_PID") || "";
  }

  function csvField(value) {
    const text = value === null || value === undefined ? "" : String(value);
    return /[",\n\r]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
  }

  /** One row per video, step and robot (socialmdp.study.data.DATA_COLUMNS). */
  function answersCsv(jsPsych, participant, list) {
    const rows = [study.columns.join(",")];
    const trials = jsPsych.data.get().filter({ trial_type: "socialmdp-video-steps" }).values();
    trials.forEach((trial, i) => {
      const video = study.videos[trial.video];
      for (const answer of trial.answers) {
        for (const shown of ["yellow", "red"]) {
          const a = answer[shown];
          const role = video.roles[shown === "yellow" ? 0 : 1];
          const values = {
            participant: participant, list: list, trial: i + 1, video: video.id, variant: video.variant,
            scenario: video.scenario === null ? "" : video.scenario, yellow_level: video.levels[0],
            red_level: video.levels[1], step: answer.step, robot: role, shown_as: shown, goal: a.goal,
            rt_ms: answer.rt_ms,
          };
          for (const s of QUESTION.socials) values[s.name] = a[s.name];
          rows.push(study.columns.map((c) => csvField(values[c])).join(","));
        }
      }
    });
    return rows.join("\n") + "\n";
  }

  function downloadLink(csv, participant) {
    const url = URL.createObjectURL(new Blob([csv], { type: "text/csv" }));
    return `<a class="jspsych-btn smdp-download" download="${participant}.csv" href="${url}">Download your answers</a>`;
  }

  async function save(csv, participant) {
    if (study.save === "jatos") {
      try {
        await jatos.submitResultData(csv);
        return { status: "saved", message: "" };
      } catch (err) {
        return { status: "failed", message: `JATOS did not store your answers. Please download them and send ` +
          `them to the experimenter. ${downloadLink(csv, participant)}` };
      }
    }
    if (study.save === "download") {
      return { status: "download", message: `Please download your answers and send them to the experimenter. ` +
        downloadLink(csv, participant) };
    }
    try {
      const response = await fetch(`submit?participant=${encodeURIComponent(participant)}`, {
        method: "POST", headers: { "Content-Type": "text/csv; charset=utf-8" }, body: csv,
      });
      const reply = await response.json().catch(() => ({}));
      if (response.ok) return { status: "saved", message: "" };
      return { status: "failed", message: `The server did not store your answers (${escapeText(reply.error || response.status)}). ` +
        `Please download them and send them to the experimenter. ${downloadLink(csv, participant)}` };
    } catch (err) {
      return { status: "failed", message: `The server could not be reached. Please download your answers and send ` +
        `them to the experimenter. ${downloadLink(csv, participant)}` };
    }
  }

  function escapeText(text) {
    const div = document.createElement("div");
    div.textContent = String(text);
    return div.innerHTML;
  }

  async function page(name) {
    const response = await fetch(name);
    if (!response.ok) throw new Error(`${name}: ${response.status}`);
    return response.text();
  }

  async function run(participant) {
    const params = new URLSearchParams(window.location.search);
    const count = study.lists.length;
    const list = params.has("list") ? Number(params.get("list")) : (fnv1a(participant) % count) + 1;
    const target = document.getElementById("smdp-experiment");
    if (!Number.isInteger(list) || list < 1 || list > count) {
      target.innerHTML = `<p class="smdp-error">This link names list ${escapeText(params.get("list"))}; the study has lists 1-${count}.</p>`;
      return;
    }
    const [consent, instructions] = await Promise.all([page("consent.html"), page("instructions.html")]);
    const ids = study.lists[list - 1];
    const state = { participant: participant, list: list, saved: null, csv: null };
    window.socialmdpStudy = state;
    const jsPsych = initJsPsych({ display_element: target });
    state.jsPsych = jsPsych;
    jsPsych.data.addProperties({ participant: participant, list: list });
    const timeline = [];
    timeline.push({
      type: jsPsychHtmlButtonResponse, stimulus: consent, choices: ["I agree", "I do not agree"],
      data: { page: "consent" },
      on_finish: (data) => {
        if (data.response !== 0) {
          state.declined = true;
          jsPsych.abortExperiment("<p>You chose not to take part. You may close this page.</p>");
        }
      },
    });
    timeline.push({
      type: jsPsychInstructions, pages: instructions.split(/<!--\s*next page\s*-->/i),
      show_clickable_nav: true, button_label_next: "Next", button_label_previous: "Back", data: { page: "instructions" },
    });
    timeline.push({ type: jsPsychPreload, video: ids.map((id) => `videos/${study.videos[id].file}`), data: { page: "preload" } });
    ids.forEach((id, i) => {
      timeline.push({
        type: jsPsychVideoSteps, video: study.videos[id], src: `videos/${study.videos[id].file}`,
        trial_number: i + 1, trial_count: ids.length, question: QUESTION,
      });
    });
    timeline.push({
      type: jsPsychCallFunction, async: true, data: { page: "save" },
      func: (done) => {
        state.csv = answersCsv(jsPsych, participant, list);
        save(state.csv, participant).then((result) => { state.saved = result; done(result); });
      },
    });
    await jsPsych.run(timeline);
    if (state.declined) {
      document.body.dataset.finished = "declined"; // nothing is saved
      return;
    }
    const result = state.saved || { status: "failed", message: "" };
    const thanks = result.status === "saved" ? "Thank you: your answers are saved." : "Thank you.";
    target.innerHTML = `<div class="smdp-end"><p>${thanks}</p><p>${result.message}</p></div>`;
    document.body.dataset.finished = result.status; // saved, download or failed
    if (study.save === "jatos" && result.status === "saved") jatos.endStudy();
  }

  function askForId() {
    const target = document.getElementById("smdp-experiment");
    target.innerHTML = `<form class="smdp-id"><p>Participant id (letters, digits, _ or -):</p>
      <input name="participant" autocomplete="off" required pattern="[A-Za-z0-9_\\-]{1,64}">
      <button class="jspsych-btn" type="submit">Start</button><p class="smdp-error"></p></form>`;
    const form = target.querySelector("form");
    form.addEventListener("submit", (e) => {
      e.preventDefault();
      const value = form.elements.participant.value.trim();
      if (!ID.test(value)) {
        form.querySelector(".smdp-error").textContent = "Use 1-64 letters, digits, _ or -.";
        return;
      }
      run(value);
    });
  }

  function start() {
    const params = new URLSearchParams(window.location.search);
    const participant = participantId(params);
    if (participant && ID.test(participant)) run(participant);
    else askForId();
  }

  if (window.jatos) jatos.onLoad(start);
  else start();
})();
